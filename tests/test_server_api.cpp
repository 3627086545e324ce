// The job server's API against a real `cubepack serve` on a free loopback port: a job from submission to its
// files, the progress stream in both framings, cancelling, the OpenAPI document, the static page.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <thread>

#include "cli_support.hpp"
#include "cubepack/server/api_routes.hpp"
#include "server_support.hpp"

namespace {

using namespace server_support;

std::vector<json> ndjsonLines(const std::string& body) {
  std::vector<json> out;
  std::istringstream in(body);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(json::parse(line));
  return out;
}

struct SseEvent {
  std::string id, event, data;
};

/// Parse a text/event-stream body (fields id, event, data; events end at a blank line).
std::vector<SseEvent> sseEvents(const std::string& body) {
  std::vector<SseEvent> out;
  SseEvent current;
  std::istringstream in(body);
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) {
      if (!current.event.empty() || !current.data.empty()) out.push_back(current);
      current = {};
      continue;
    }
    const auto colon = line.find(':');
    const std::string field = line.substr(0, colon);
    std::string value = colon == std::string::npos ? "" : line.substr(colon + 1);
    if (!value.empty() && value[0] == ' ') value.erase(0, 1);
    if (field == "id") current.id = value;
    else if (field == "event") current.event = value;
    else if (field == "data") current.data += value;
  }
  return out;
}

/// A number of the stream (null for a non-finite value) equals a field of series.csv exactly.
void expectSameNumber(const json& streamed, const std::string& csv_field, const std::string& what) {
  const double from_csv = std::stod(csv_field);
  if (streamed.is_null()) EXPECT_FALSE(std::isfinite(from_csv)) << what;
  else EXPECT_EQ(streamed.get<double>(), from_csv) << what;
}

class ServerApi : public ::testing::Test {
 protected:
  void SetUp() override { data_ = freshFolder("cubepack-server-api") / "data"; }
  void TearDown() override { fs::remove_all(data_.parent_path()); }
  fs::path data_;
};

TEST_F(ServerApi, SmallJobStreamsItsSeriesAndServesItsFiles) {
  ServerProcess server(data_);
  ASSERT_TRUE(server.listening());
  auto c = server.client();

  auto posted = c.Post("/api/jobs", smallJob().dump(), "application/json");
  ASSERT_TRUE(posted);
  ASSERT_EQ(posted->status, 201) << posted->body;
  const json created = json::parse(posted->body);
  const std::string id = created["id"];
  EXPECT_EQ(posted->get_header_value("Location"), "/api/jobs/" + id);
  EXPECT_EQ(posted->get_header_value("Content-Type"), "application/json; charset=utf-8");
  EXPECT_EQ(posted->get_header_value("Content-Length"), std::to_string(posted->body.size()));
  EXPECT_EQ(created["name"], "small");
  EXPECT_TRUE(created["status"] == "queued" || created["status"] == "running");
  EXPECT_EQ(created["job"]["particle"]["count"], 40);  // the filled-in job
  EXPECT_EQ(created["links"]["progress"], "/api/jobs/" + id + "/progress");

  // Follow the stream from the first record to the end of the job.
  auto streamed = c.Get("/api/jobs/" + id + "/progress");
  ASSERT_TRUE(streamed);
  ASSERT_EQ(streamed->status, 200);
  EXPECT_EQ(streamed->get_header_value("Content-Type"), "application/x-ndjson");
  const auto records = ndjsonLines(streamed->body);

  const json done = waitForStatus(c, id, {"done", "failed", "cancelled"});
  ASSERT_EQ(done["status"], "done") << done.dump();
  EXPECT_EQ(done["progress"], 1.0);
  EXPECT_EQ(done["phase"], "done");
  EXPECT_TRUE(done["loose_density"].is_number());
  EXPECT_FALSE(done["started_at"].is_null());
  EXPECT_FALSE(done["finished_at"].is_null());
  std::set<std::string> files;
  for (const auto& f : done["files"]) files.insert(f["name"]);
  for (const char* name : {"job.json", "series.csv", "summary.json", "result.h5"}) EXPECT_TRUE(files.count(name)) << name;

  // The streamed records are the rows of series.csv, value for value.
  auto csv = c.Get("/api/jobs/" + id + "/files/series.csv");
  ASSERT_TRUE(csv);
  ASSERT_EQ(csv->status, 200);
  EXPECT_EQ(csv->get_header_value("Content-Type"), "text/csv; charset=utf-8");
  EXPECT_EQ(csv->get_header_value("Content-Disposition"), "attachment; filename=\"series.csv\"");
  const auto rows = cli_support::lines(csv->body);
  ASSERT_GT(rows.size(), 10u);
  ASSERT_EQ(records.size(), rows.size() - 1);
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto f = cli_support::fields(rows[i + 1]);
    ASSERT_EQ(f.size(), 11u);
    const json& r = records[i];
    const std::string where = "record " + std::to_string(i);
    EXPECT_EQ(r["seq"], static_cast<long>(i));
    EXPECT_EQ(r["step"], std::stol(f[0])) << where;
    expectSameNumber(r["time"], f[1], where + " time");
    EXPECT_EQ(r["phase"], f[2]) << where;
    expectSameNumber(r["density"], f[3], where + " density");
    expectSameNumber(r["density_error"], f[4], where + " density_error");
    expectSameNumber(r["mean_cn"], f[5], where + " mean_cn");
    expectSameNumber(r["kinetic_energy"], f[6], where + " kinetic_energy");
    expectSameNumber(r["bed_height"], f[7], where + " bed_height");
    for (int k = 0; k < 3; ++k) expectSameNumber(r["container_displacement"][k], f[8 + k], where + " displacement");
  }
  EXPECT_EQ(records.back()["phase"], "done");

  auto summary = c.Get("/api/jobs/" + id + "/files/summary.json?inline=1");
  ASSERT_TRUE(summary);
  EXPECT_EQ(summary->status, 200);
  EXPECT_FALSE(summary->has_header("Content-Disposition"));
  EXPECT_EQ(json::parse(summary->body), done["summary"]);

  auto result = c.Get("/api/jobs/" + id + "/files/result.h5");
  ASSERT_TRUE(result);
  EXPECT_EQ(result->status, 200);
  EXPECT_EQ(result->get_header_value("Content-Type"), "application/x-hdf5");
  ASSERT_GT(result->body.size(), 8u);
  EXPECT_EQ(result->body.substr(0, 8), std::string("\x89HDF\r\n\x1a\n", 8));
  EXPECT_EQ(result->get_header_value("Content-Length"), std::to_string(result->body.size()));
  auto part = c.Get("/api/jobs/" + id + "/files/result.h5", {{"Range", "bytes=4-11"}});
  ASSERT_TRUE(part);
  EXPECT_EQ(part->status, 206);
  EXPECT_EQ(part->body, result->body.substr(4, 8));
  auto outside = c.Get("/api/jobs/" + id + "/files/result.h5", {{"Range", "bytes=99999999-"}});
  ASSERT_TRUE(outside);
  EXPECT_EQ(outside->status, 416);

  // The renderer's outputs: the picture as a PNG, the final packing as VTK XML for ParaView.
  auto png = c.Get("/api/jobs/" + id + "/files/packing.png");
  ASSERT_TRUE(png);
  EXPECT_EQ(png->status, 200);
  EXPECT_EQ(png->get_header_value("Content-Type"), "image/png");
  ASSERT_GT(png->body.size(), 8u);
  EXPECT_EQ(png->body.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  for (const char* name : {"packing.vtu", "packing_0000.vtu"}) {
    auto vtu = c.Get("/api/jobs/" + id + "/files/" + name);
    ASSERT_TRUE(vtu) << name;
    EXPECT_EQ(vtu->status, 200) << name;
    EXPECT_NE(vtu->body.find("<VTKFile type=\"UnstructuredGrid\""), std::string::npos) << name;
  }
  auto pvd = c.Get("/api/jobs/" + id + "/files/packing.pvd");
  ASSERT_TRUE(pvd);
  EXPECT_NE(pvd->body.find("packing_0000.vtu"), std::string::npos);

  auto job_json = c.Get("/api/jobs/" + id + "/files/job.json");
  ASSERT_TRUE(job_json);
  EXPECT_EQ(json::parse(job_json->body)["name"], "small");
  auto missing = c.Get("/api/jobs/" + id + "/files/packing_9999.vtu");  // an allowed name no job of this size writes
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);

  // SSE of the finished job: the same records with their ids, then the end; Last-Event-ID resumes after it.
  auto sse = c.Get("/api/jobs/" + id + "/progress", {{"Accept", "text/event-stream"}});
  ASSERT_TRUE(sse);
  EXPECT_EQ(sse->get_header_value("Content-Type"), "text/event-stream");
  const auto events = sseEvents(sse->body);
  ASSERT_EQ(events.size(), records.size() + 1);
  for (std::size_t i = 0; i < records.size(); ++i) {
    EXPECT_EQ(events[i].event, "progress");
    EXPECT_EQ(events[i].id, std::to_string(i));
    EXPECT_EQ(json::parse(events[i].data), records[i]);
  }
  EXPECT_EQ(events.back().event, "end");
  EXPECT_EQ(json::parse(events.back().data)["status"], "done");
  auto resumed = c.Get("/api/jobs/" + id + "/progress", {{"Accept", "text/event-stream"}, {"Last-Event-ID", "5"}});
  ASSERT_TRUE(resumed);
  const auto after = sseEvents(resumed->body);
  ASSERT_EQ(after.size(), records.size() - 6 + 1);
  EXPECT_EQ(after.front().id, "6");
  auto by_param = c.Get("/api/jobs/" + id + "/progress?after=" + std::to_string(records.size() - 2));
  ASSERT_TRUE(by_param);
  EXPECT_EQ(ndjsonLines(by_param->body).size(), 1u);

  auto list = parseBody(c.Get("/api/jobs"));
  ASSERT_EQ(list["jobs"].size(), 1u);
  EXPECT_EQ(list["jobs"][0]["id"], id);
  auto health = parseBody(c.Get("/api/health"));
  EXPECT_EQ(health["status"], "ok");
  EXPECT_EQ(health["queue_length"], 0);
  EXPECT_EQ(health["workers"], 1);
  EXPECT_EQ(server.stop(SIGTERM), 0);
}

TEST_F(ServerApi, LiveSseStreamResumesAfterLastEventId) {
  ServerProcess server(data_);
  ASSERT_TRUE(server.listening());
  auto c = server.client();
  const std::string id = submit(c, smallJob());
  ASSERT_FALSE(id.empty());
  // Read the live stream only up to a few events, then hang up, as a browser losing its connection does.
  std::string first_part;
  c.Get("/api/jobs/" + id + "/progress", {{"Accept", "text/event-stream"}},
        [&](const char* data, std::size_t length) {
          first_part.append(data, length);
          return sseEvents(first_part).size() < 3;
        });
  const auto first = sseEvents(first_part);
  ASSERT_GE(first.size(), 3u);
  const std::string last_id = first[2].id;
  auto rest = c.Get("/api/jobs/" + id + "/progress", {{"Accept", "text/event-stream"}, {"Last-Event-ID", last_id}});
  ASSERT_TRUE(rest);
  const auto events = sseEvents(rest->body);
  ASSERT_GE(events.size(), 2u);
  EXPECT_EQ(events.front().id, std::to_string(std::stol(last_id) + 1));
  for (std::size_t i = 0; i + 1 < events.size(); ++i)
    EXPECT_EQ(events[i].id, std::to_string(std::stol(last_id) + 1 + static_cast<long>(i)));
  EXPECT_EQ(events.back().event, "end");
  EXPECT_EQ(json::parse(events.back().data)["status"], "done");
  const auto rows = cli_support::lines(cli_support::readText(data_ / "jobs" / id / "series.csv"));
  EXPECT_EQ(std::stol(last_id) + 1 + static_cast<long>(events.size()) - 1, static_cast<long>(rows.size()) - 1);
}

// A minute under the sanitizers; the hub's fan-out is also tested on its own in test_server_parts.
TEST_F(ServerApi, ManyWatchersEachGetEveryRecordSlow) {
  ServerProcess server(data_);
  ASSERT_TRUE(server.listening());
  auto c = server.client();
  const std::string id = submit(c, smallJob());
  ASSERT_FALSE(id.empty());
  constexpr int kWatchers = 24;
  std::vector<std::string> bodies(kWatchers);
  std::vector<std::thread> watchers;
  for (int i = 0; i < kWatchers; ++i)
    watchers.emplace_back([&, i] {
      auto own = server.client();
      if (i % 3 == 2) {  // one in three hangs up after the first records
        own.Get("/api/jobs/" + id + "/progress", [](const char*, std::size_t) { return false; });
        return;
      }
      auto r = own.Get("/api/jobs/" + id + "/progress");
      if (r) bodies[i] = r->body;
    });
  for (auto& w : watchers) w.join();
  ASSERT_EQ(waitForStatus(c, id, {"done", "failed", "cancelled"})["status"], "done");
  const std::string series = cli_support::readText(data_ / "jobs" / id / "series.csv");
  const auto rows = cli_support::lines(series).size() - 1;
  for (int i = 0; i < kWatchers; ++i) {
    if (i % 3 == 2) continue;
    EXPECT_EQ(ndjsonLines(bodies[i]).size(), rows) << "watcher " << i;
    EXPECT_EQ(bodies[i], bodies[0]) << "watcher " << i;
  }
  EXPECT_EQ(parseBody(c.Get("/api/health"))["status"], "ok");
}

TEST_F(ServerApi, CancelsQueuedAndRunningJobsAndMovesOn) {
  ServerProcess server(data_, {"--workers", "1"});
  ASSERT_TRUE(server.listening());
  auto c = server.client();
  const std::string running = submit(c, longJob());
  ASSERT_FALSE(running.empty());
  ASSERT_EQ(waitForStatus(c, running, {"running"})["status"], "running");
  const std::string queued = submit(c, longJob());
  const std::string next = submit(c, smallJob());
  ASSERT_FALSE(queued.empty());
  ASSERT_FALSE(next.empty());
  EXPECT_EQ(parseBody(c.Get("/api/health"))["queue_length"], 2);

  auto cancel_queued = c.Delete("/api/jobs/" + queued);
  ASSERT_TRUE(cancel_queued);
  EXPECT_EQ(cancel_queued->status, 202);
  EXPECT_EQ(json::parse(cancel_queued->body)["status"], "cancelled");

  auto cancel_running = c.Delete("/api/jobs/" + running);
  ASSERT_TRUE(cancel_running);
  EXPECT_EQ(cancel_running->status, 202);
  EXPECT_EQ(waitForStatus(c, running, {"cancelled", "done", "failed"}, 60)["status"], "cancelled");

  // The worker moves on to the next job.
  EXPECT_EQ(waitForStatus(c, next, {"done", "failed", "cancelled"})["status"], "done");
  auto again = c.Delete("/api/jobs/" + next);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 409);
  EXPECT_TRUE(json::parse(again->body)["error"].is_string());
  auto unknown = c.Delete("/api/jobs/00000000-0000-4000-8000-000000000000");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404);

  // The cancelled jobs' streams end with their status.
  for (const auto& id : {queued, running}) {
    auto sse = c.Get("/api/jobs/" + id + "/progress", {{"Accept", "text/event-stream"}});
    ASSERT_TRUE(sse);
    const auto events = sseEvents(sse->body);
    ASSERT_FALSE(events.empty());
    EXPECT_EQ(events.back().event, "end");
    EXPECT_EQ(json::parse(events.back().data)["status"], "cancelled");
  }
}

TEST_F(ServerApi, InvalidJobsGetTheMessagesOfValidate) {
  ServerProcess server(data_, {"--max-particles", "1000", "--max-queued", "1"});
  ASSERT_TRUE(server.listening());
  auto c = server.client();

  json bad = smallJob();
  bad["vibration"]["frequency"] = -50;
  bad["particle"]["spheres_per_edge"] = 0;
  auto r = c.Post("/api/jobs", bad.dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 400);
  const json body = json::parse(r->body);
  // `cubepack validate` on the same job prints the same errors, one "field: message" per line.
  const fs::path folder = data_.parent_path();
  { std::ofstream(folder / "bad.json") << bad.dump(); }
  const auto validate = cli_support::runIn(folder, CUBEPACK_BINARY, "validate bad.json");
  EXPECT_EQ(validate.code, 2);
  const auto printed = cli_support::lines(validate.err);
  ASSERT_EQ(body["errors"].size(), printed.size()) << validate.err;
  for (std::size_t i = 0; i < printed.size(); ++i)
    EXPECT_EQ(body["errors"][i]["field"].get<std::string>() + ": " + body["errors"][i]["error"].get<std::string>(),
              printed[i]);
  EXPECT_EQ(body["field"], body["errors"][0]["field"]);
  EXPECT_EQ(body["error"], body["errors"][0]["error"]);

  json big = smallJob();
  big["particle"]["count"] = 5000;
  auto too_big = c.Post("/api/jobs", big.dump(), "application/json");
  ASSERT_TRUE(too_big);
  EXPECT_EQ(too_big->status, 400);
  EXPECT_EQ(json::parse(too_big->body)["field"], "particle.count");
  EXPECT_NE(json::parse(too_big->body)["error"].get<std::string>().find("--max-particles"), std::string::npos);

  json endless = smallJob();
  endless["vibration"]["cycles"] = 1e6;
  auto too_long = c.Post("/api/jobs", endless.dump(), "application/json");
  ASSERT_TRUE(too_long);
  EXPECT_EQ(too_long->status, 400);
  EXPECT_EQ(json::parse(too_long->body)["field"], "vibration.cycles");

  // One job runs, one waits: the queue (of length 1) is full.
  const std::string running = submit(c, longJob());
  ASSERT_EQ(waitForStatus(c, running, {"running"})["status"], "running");
  EXPECT_FALSE(submit(c, longJob()).empty());
  auto full = c.Post("/api/jobs", longJob().dump(), "application/json");
  ASSERT_TRUE(full);
  EXPECT_EQ(full->status, 503);
  EXPECT_TRUE(json::parse(full->body)["error"].is_string());
}

TEST_F(ServerApi, OpenApiDocumentDescribesEveryRoute) {
  ServerProcess server(data_);
  ASSERT_TRUE(server.listening());
  auto c = server.client();
  const json doc = parseBody(c.Get("/api/openapi.json"));
  ASSERT_TRUE(doc.is_object());
  EXPECT_EQ(doc["openapi"].get<std::string>().substr(0, 2), "3.");

  std::set<std::pair<std::string, std::string>> documented, routed;
  for (const auto& [path, item] : doc["paths"].items())
    for (const auto& [method, operation] : item.items())
      if (method != "parameters") documented.insert({method, path});
  for (const auto& route : cubepack::server::apiRoutes()) {
    std::string method = route.method;
    for (auto& ch : method) ch = static_cast<char>(std::tolower(ch));
    routed.insert({method, route.path});
  }
  EXPECT_EQ(documented, routed);

  // Each documented operation answers on the live server with one of its documented statuses.
  const std::string id = submit(c, longJob());
  ASSERT_FALSE(id.empty());
  for (const auto& [method, path] : documented) {
    std::string concrete = path;
    auto put = [&](const std::string& name, const std::string& value) {
      const auto at = concrete.find("{" + name + "}");
      if (at != std::string::npos) concrete.replace(at, name.size() + 2, value);
    };
    put("id", id);
    put("name", "job.json");
    ASSERT_TRUE(method == "get" || method == "post" || method == "delete") << method;
    httplib::Result r = method == "get"    ? c.Get(concrete + (concrete.ends_with("/progress") ? "?after=1000000" : ""))
                        : method == "post" ? c.Post(concrete, smallJob().dump(), "application/json")
                                           : c.Delete(concrete);
    ASSERT_TRUE(r) << method << " " << concrete;
    const auto& responses = doc["paths"][path][method]["responses"];
    EXPECT_TRUE(responses.contains(std::to_string(r->status))) << method << " " << concrete << " -> " << r->status;
  }
}

TEST_F(ServerApi, ServesTheStaticPageAndNothingElseFromDisk) {
  const fs::path web = data_.parent_path() / "web";
  fs::create_directories(web / "node_modules" / "uplot" / "dist");
  { std::ofstream(web / "index.html") << "<!doctype html><title>cubepack</title>"; }
  { std::ofstream(web / "app.js") << "console.log(1);"; }
  { std::ofstream(web / "node_modules" / "uplot" / "dist" / "uPlot.min.css") << ".u{}"; }
  { std::ofstream(data_.parent_path() / "secret.txt") << "secret"; }
  ServerProcess server(data_, {"--web", web.string()});
  ASSERT_TRUE(server.listening());
  auto c = server.client();
  auto index = c.Get("/");
  ASSERT_TRUE(index);
  EXPECT_EQ(index->status, 200);
  EXPECT_EQ(index->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_EQ(index->body, "<!doctype html><title>cubepack</title>");
  auto app = c.Get("/app.js");
  ASSERT_TRUE(app);
  EXPECT_EQ(app->status, 200);
  EXPECT_EQ(app->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
  auto css = c.Get("/vendor/uPlot.min.css");
  ASSERT_TRUE(css);
  EXPECT_EQ(css->status, 200);
  EXPECT_EQ(css->body, ".u{}");
  for (const char* path : {"/missing.js", "/../secret.txt", "/%2e%2e/secret.txt", "/node_modules/uplot/dist/uPlot.min.css",
                           "/vendor/../index.html", "/.hidden", "/web/index.html"}) {
    auto r = c.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 404) << path;
    EXPECT_TRUE(parseBody(r).contains("error")) << path;
  }
}

}  // namespace
