// Studies through the server: submitted, streamed, their files served, cancelled, and taken up again after the
// server is killed; their tables equal those `cubepack study` writes for the same study.
#include <gtest/gtest.h>

#include "cli_support.hpp"
#include "server_support.hpp"

namespace {

using namespace server_support;
using cli_support::withoutWallTime;

/// A two-member study (Γ = 2 and 4, one seed) of the small job: one shared pour, then two short members.
json twoMemberStudy() {
  json base = smallJob();
  base.erase("name");
  base.erase("seed");
  base["vibration"].erase("gamma");
  return {{"name", "two"}, {"base", base}, {"vary", {{"vibration.gamma", {2, 4}}}}, {"seeds", 1}};
}

/// The records of a finished NDJSON stream.
std::vector<json> ndjsonRecords(const std::string& body) {
  std::vector<json> out;
  for (const auto& line : cli_support::lines(body))
    if (!line.empty()) out.push_back(json::parse(line));
  return out;
}

/// Submit `study`; returns the study object the server answers with 201 (null for any other answer).
json submitStudy(httplib::Client& c, const json& study) {
  auto r = c.Post("/api/studies", study.dump(), "application/json");
  if (!r || r->status != 201) return nullptr;
  return parseBody(r);
}

json waitForStudy(httplib::Client& c, const std::string& id, const std::vector<std::string>& statuses,
                  double seconds = 120) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  json study;
  while (std::chrono::steady_clock::now() < deadline) {
    study = parseBody(c.Get("/api/studies/" + id));
    if (study.is_object())
      for (const auto& s : statuses)
        if (study.value("status", "") == s) return study;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return study;
}

class ServerStudies : public ::testing::Test {
 protected:
  void SetUp() override { work_ = freshFolder("cubepack-server-studies"); }
  void TearDown() override { fs::remove_all(work_); }

  /// members.csv of the same study run by `cubepack study`.
  std::string cliMembersTable(const json& study) {
    { std::ofstream(work_ / "study.json") << study.dump(); }
    const auto run = cli_support::runIn(work_, CUBEPACK_BINARY, "study study.json --out reference --parallel 2");
    EXPECT_EQ(run.code, 0) << run.err;
    return readText(work_ / "reference" / "members.csv");
  }

  fs::path work_;
};

TEST_F(ServerStudies, TwoMemberStudyStreamsItsMembersServesItsFilesAndEndsWithTheCliTables) {
  json study = twoMemberStudy();
  study["base"]["particle"]["count"] = 20;  // run twice (here and by the CLI): the smallest bed that is a bed
  const std::string reference = cliMembersTable(study);

  ServerProcess server(work_ / "data", {"--workers", "2"});
  ASSERT_TRUE(server.listening());
  auto c = server.client();
  auto posted = c.Post("/api/studies", study.dump(), "application/json");
  ASSERT_TRUE(posted);
  ASSERT_EQ(posted->status, 201) << posted->body;
  const json created = json::parse(posted->body);
  const std::string id = created.at("id");
  EXPECT_EQ(posted->get_header_value("Location"), "/api/studies/" + id);
  EXPECT_EQ(created["counts"]["members"], 2);
  EXPECT_EQ(created["counts"]["pours"], 1);
  ASSERT_EQ(created["members"].size(), 2u);
  EXPECT_EQ(created["members"][0]["name"], "gamma=2_seed=1");

  // The stream, followed from the start to the study's end. NDJSON has no heartbeat: the stream is silent
  // while the pour runs, which under the sanitizers on a busy machine can exceed the client's usual 60 s.
  c.set_read_timeout(600, 0);
  auto streamed = c.Get("/api/studies/" + id + "/progress");
  ASSERT_TRUE(streamed);
  ASSERT_EQ(streamed->status, 200);
  const auto records = ndjsonRecords(streamed->body);
  ASSERT_GE(records.size(), 7u) << streamed->body;  // submitted, pour running/done, 2 x member running/done, end
  for (std::size_t i = 0; i < records.size(); ++i) EXPECT_EQ(records[i]["seq"], static_cast<long>(i));
  EXPECT_EQ(records.front()["kind"], "submitted");
  EXPECT_EQ(records.back()["kind"], "study");
  EXPECT_EQ(records.back()["status"], "done");
  std::size_t pour_done = records.size(), first_member = records.size();
  int results = 0;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto& r = records[i];
    if (r["kind"] == "pour" && r["status"] == "done") pour_done = std::min(pour_done, i);
    if (r["kind"] == "member") first_member = std::min(first_member, i);
    if (r["kind"] == "member" && r["status"] == "done") {
      ++results;
      ASSERT_TRUE(r.contains("result")) << r.dump();
      EXPECT_GT(r["result"]["final_whole_bed"].get<double>(), 0.3) << r.dump();
      EXPECT_TRUE(r["values"].contains("vibration.gamma"));
    }
  }
  EXPECT_LT(pour_done, first_member) << "a member started before its pour was done";
  EXPECT_EQ(results, 2);

  // The study, its files and its tables: those of `cubepack study`, but for the wall times.
  const json done = parseBody(c.Get("/api/studies/" + id));
  EXPECT_EQ(done["status"], "done");
  EXPECT_EQ(done["counts"]["done"], 2);
  std::vector<std::string> names;
  for (const auto& f : done["files"]) names.push_back(f["name"]);
  for (const char* name : {"summary.json", "summary.csv", "members.csv", "study.json", "density_vs_gamma.png",
                           "cn_vs_density.png"})
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  auto table = c.Get("/api/studies/" + id + "/files/members.csv");
  ASSERT_TRUE(table);
  ASSERT_EQ(table->status, 200);
  EXPECT_EQ(withoutWallTime(table->body), withoutWallTime(reference));
  auto picture = c.Get("/api/studies/" + id + "/files/density_vs_gamma.png");
  ASSERT_TRUE(picture);
  EXPECT_EQ(picture->status, 200);
  EXPECT_EQ(picture->get_header_value("Content-Type"), "image/png");
  EXPECT_EQ(picture->body.substr(1, 3), "PNG");
  for (const char* bad : {"jobs.db", "..%2Fjobs.db", "notes.txt", "members.csv.tmp"}) {
    auto r = c.Get(std::string("/api/studies/") + id + "/files/" + bad);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 404) << bad;
  }

  // The job list shows which study each of its jobs belongs to.
  const json jobs = parseBody(c.Get("/api/jobs"))["jobs"];
  ASSERT_EQ(jobs.size(), 3u);
  int members = 0, pours = 0;
  for (const auto& job : jobs) {
    ASSERT_TRUE(job["study"].is_object()) << job.dump();
    EXPECT_EQ(job["study"]["id"], id);
    members += job["study"]["role"] == "member";
    pours += job["study"]["role"] == "pour";
  }
  EXPECT_EQ(members, 2);
  EXPECT_EQ(pours, 1);

  // Server-Sent Events resume after the record the client names, and end with the study's status.
  httplib::Headers headers = {{"Accept", "text/event-stream"}, {"Last-Event-ID", "2"}};
  auto sse = c.Get("/api/studies/" + id + "/progress", headers);
  ASSERT_TRUE(sse);
  EXPECT_EQ(sse->get_header_value("Content-Type"), "text/event-stream");
  EXPECT_EQ(sse->body.rfind("id: 3\n", 0), 0u) << sse->body.substr(0, 200);
  EXPECT_NE(sse->body.find("event: end\ndata: {\"status\":\"done\"}"), std::string::npos);

  // A study that has ended cannot be cancelled; an unknown one is not found.
  auto again = c.Delete("/api/studies/" + id);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 409);
  auto unknown = c.Get("/api/studies/00000000-0000-4000-8000-000000000000");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404);
}

TEST_F(ServerStudies, BadStudiesAreRefusedWithTheirFieldAndNothingIsStored) {
  ServerProcess server(work_ / "data", {"--max-particles", "50", "--max-study-members", "3"});
  ASSERT_TRUE(server.listening());
  auto c = server.client();
  struct Case {
    const char* what;
    json study;
    std::string field;  // the start of the field the answer names
  };
  json unknown_field = twoMemberStudy();
  unknown_field["vary"] = {{"vibration.gammma", {2, 4}}};
  json too_many = twoMemberStudy();
  too_many["seeds"] = 2;  // 4 members > 3
  json over_limit = twoMemberStudy();
  over_limit["vary"] = {{"particle.count", {40, 60}}};
  json no_values = twoMemberStudy();
  no_values["vary"] = {{"vibration.gamma", json::array()}};
  const std::vector<Case> cases = {{"unknown field", unknown_field, "vary"},
                                   {"too many members", too_many, "vary"},
                                   {"member over a job limit", over_limit, "vary"},
                                   {"an axis without values", no_values, "vary"}};
  for (const auto& bad : cases) {
    auto r = c.Post("/api/studies", bad.study.dump(), "application/json");
    ASSERT_TRUE(r) << bad.what;
    EXPECT_EQ(r->status, 400) << bad.what << ": " << r->body;
    const json body = parseBody(r);
    EXPECT_EQ(body.value("field", "").rfind(bad.field, 0), 0u) << bad.what << ": " << r->body;
    EXPECT_FALSE(body.value("error", "").empty()) << bad.what;
  }
  auto not_json = c.Post("/api/studies", "{\"name\": ", "application/json");
  ASSERT_TRUE(not_json);
  EXPECT_EQ(not_json->status, 400);
  EXPECT_TRUE(parseBody(c.Get("/api/studies"))["studies"].empty());
  EXPECT_TRUE(parseBody(c.Get("/api/jobs"))["jobs"].empty());
}

TEST_F(ServerStudies, CancelStopsTheQueuedAndRunningMembersAtOnceSlow) {
  json study = twoMemberStudy();
  study["base"]["vibration"]["cycles"] = 5000;  // members that run far longer than the test waits
  ServerProcess server(work_ / "data", {"--workers", "1"});
  ASSERT_TRUE(server.listening());
  auto c = server.client();
  const json created = submitStudy(c, study);
  ASSERT_TRUE(created.is_object()) << "the study was not accepted with 201";
  const std::string id = created["id"];
  const std::string first = created["members"][0]["job"];
  const json running = waitForStatus(c, first, {"running"});
  ASSERT_EQ(running["status"], "running");

  const auto asked = std::chrono::steady_clock::now();
  auto cancelled = c.Delete("/api/studies/" + id);
  ASSERT_TRUE(cancelled);
  EXPECT_EQ(cancelled->status, 202) << cancelled->body;
  const json ended = waitForStudy(c, id, {"cancelled"}, 30);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - asked).count();
  EXPECT_EQ(ended["status"], "cancelled") << ended.dump();
  EXPECT_LT(seconds, 5.0);
  EXPECT_EQ(ended["counts"]["cancelled"], 2);
  EXPECT_EQ(ended["pours"][0]["status"], "done");
  EXPECT_FALSE(fs::exists(work_ / "data" / "jobs" / first / "checkpoint.h5"));
  const auto records = ndjsonRecords(c.Get("/api/studies/" + id + "/progress")->body);
  ASSERT_FALSE(records.empty());
  EXPECT_EQ(records.back()["kind"], "study");
  EXPECT_EQ(records.back()["status"], "cancelled");
  // The server goes on with other work.
  const std::string next = submit(c, smallJob());
  EXPECT_EQ(waitForStatus(c, next, {"done", "failed"})["status"], "done");
}

TEST_F(ServerStudies, AKilledServerTakesTheStudyUpAgainAndEndsWithTheSameTablesSlow) {
  json study = twoMemberStudy();
  // Long enough members that the first writes several checkpoints before it ends, however fast the machine:
  // at 2 cycles a member took 0.1 s on an idle core and ended before its first checkpoint.
  study["base"]["vibration"]["cycles"] = 60;
  study["base"]["output"]["checkpoint_every"] = 0.1;
  const std::string reference = cliMembersTable(study);

  std::string id, first;
  {
    ServerProcess server(work_ / "data", {"--workers", "1"});
    ASSERT_TRUE(server.listening());
    auto c = server.client();
    const json created = submitStudy(c, study);
    ASSERT_TRUE(created.is_object()) << "the study was not accepted with 201";
    id = created["id"];
    first = created["members"][0]["job"];
    // Killed while the first member runs, after its first checkpoint.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
    while (std::chrono::steady_clock::now() < deadline &&
           !fs::exists(work_ / "data" / "jobs" / first / "checkpoint.h5"))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_TRUE(fs::exists(work_ / "data" / "jobs" / first / "checkpoint.h5"));
    server.stop(SIGKILL);
  }
  ServerProcess again(work_ / "data", {"--workers", "1"});
  ASSERT_TRUE(again.listening());
  auto c = again.client();
  // One stream over both servers: the records from before the kill, numbered on after it, to the study's end.
  const auto records = ndjsonRecords(c.Get("/api/studies/" + id + "/progress")->body);
  ASSERT_FALSE(records.empty());
  int first_started = 0;
  for (std::size_t i = 0; i < records.size(); ++i) {
    EXPECT_EQ(records[i]["seq"], static_cast<long>(i));
    first_started += records[i].value("job", "") == first && records[i]["status"] == "running";
  }
  EXPECT_GE(first_started, 1);
  EXPECT_EQ(records.front()["kind"], "submitted");
  EXPECT_EQ(records.back()["kind"], "study");
  EXPECT_EQ(records.back()["status"], "done");
  const json done = parseBody(c.Get("/api/studies/" + id));
  EXPECT_EQ(done["counts"]["done"], 2);
  EXPECT_EQ(done["counts"]["pours"], 1);  // nothing was submitted twice
  EXPECT_EQ(parseBody(c.Get("/api/jobs"))["jobs"].size(), 3u);
  EXPECT_EQ(withoutWallTime(readText(work_ / "data" / "studies" / id / "members.csv")), withoutWallTime(reference));
}

}  // namespace
