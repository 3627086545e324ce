// What the page's form asks before submitting: the default job (GET /api/defaults, the filled-in
// examples/default.json) and a job's cost against this server's limits (POST /api/jobs/estimate), which
// validates as POST /api/jobs does, stores nothing, and is guarded as every state-changing request is.
#include <gtest/gtest.h>

#include "cli_support.hpp"
#include "server_support.hpp"

namespace {

using namespace server_support;

class ServerEstimate : public ::testing::Test {
 protected:
  void SetUp() override { data_ = freshFolder("cubepack-server-estimate") / "data"; }
  void TearDown() override { fs::remove_all(data_.parent_path()); }
  fs::path data_;
};

httplib::Result estimate(httplib::Client& c, const json& job) {
  return c.Post("/api/jobs/estimate", job.dump(), "application/json");
}

/// The limit row of `quantity` in an estimate, or null.
json limitRow(const json& answer, const std::string& quantity) {
  for (const auto& row : answer["limits"])
    if (row["quantity"] == quantity) return row;
  return nullptr;
}

TEST_F(ServerEstimate, DefaultsAreWhatValidatePrintsForTheDefaultJob) {
  ServerProcess server(data_);
  ASSERT_TRUE(server.listening());
  auto c = server.client();
  auto r = c.Get("/api/defaults");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json; charset=utf-8");
  const json defaults = json::parse(r->body);

  const auto validate = cli_support::runIn(data_.parent_path(), CUBEPACK_BINARY,
                                           cli_support::quoted(fs::path(CUBEPACK_SOURCE_DIR) / "examples" / "default.json")
                                               .insert(0, "validate "));
  ASSERT_EQ(validate.code, 0) << validate.err;
  EXPECT_EQ(defaults, json::parse(validate.out));
  EXPECT_EQ(defaults["name"], "default");
  EXPECT_EQ(defaults["particle"]["count"], 600);

  // The default job is one this server takes as it is.
  auto answer = estimate(c, defaults);
  ASSERT_TRUE(answer);
  ASSERT_EQ(answer->status, 200) << answer->body;
  EXPECT_EQ(json::parse(answer->body)["accepted"], true) << answer->body;
}

TEST_F(ServerEstimate, EstimateGivesTheCostAndEachLimitAndStoresNothing) {
  ServerProcess server(data_, {"--max-particles", "1000", "--max-sphere-steps", "1e8"});
  ASSERT_TRUE(server.listening());
  auto c = server.client();

  auto r = estimate(c, smallJob());
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const json small = json::parse(r->body);
  EXPECT_EQ(small["name"], "small");
  EXPECT_EQ(small["accepted"], true);
  EXPECT_EQ(small["particles"], 40);
  EXPECT_EQ(small["element_spheres"], 40 * 8);
  EXPECT_EQ(small["surface_spheres"], 40 * 8);
  EXPECT_GT(small["memory_bytes"].get<double>(), 1e8);
  EXPECT_GT(small["time_step"].get<double>(), 0);
  EXPECT_GT(small["simulated_time"].get<double>(), 2 / 50.0);  // at least the vibration: 2 cycles at 50 Hz
  EXPECT_GT(small["longest_simulated_time"].get<double>(), small["simulated_time"].get<double>());
  EXPECT_DOUBLE_EQ(small["sphere_steps"].get<double>(), small["steps"].get<double>() * 320);
  ASSERT_TRUE(small["throughput"].is_number());
  EXPECT_DOUBLE_EQ(small["wall_time"].get<double>(),
                   small["sphere_steps"].get<double>() / small["throughput"].get<double>());
  ASSERT_EQ(small["limits"].size(), 5u);
  const std::vector<std::pair<std::string, std::string>> flags = {{"particles", "--max-particles"},
                                                                  {"longest_simulated_time", "--max-simulated-time"},
                                                                  {"element_spheres", "--max-element-spheres"},
                                                                  {"memory_bytes", "--max-memory"},
                                                                  {"sphere_steps", "--max-sphere-steps"}};
  for (std::size_t i = 0; i < flags.size(); ++i) {
    const json& row = small["limits"][i];
    EXPECT_EQ(row["quantity"], flags[i].first);
    EXPECT_EQ(row["flag"], flags[i].second);
    EXPECT_EQ(row["exceeded"], false) << row.dump();
    EXPECT_FALSE(row.contains("error")) << row.dump();
  }
  EXPECT_EQ(limitRow(small, "particles")["limit"], 1000);
  EXPECT_EQ(limitRow(small, "sphere_steps")["limit"], 1e8);
  EXPECT_EQ(limitRow(small, "sphere_steps")["value"], small["sphere_steps"]);

  // More particles cost more, in proportion.
  json more = smallJob();
  more["particle"]["count"] = 80;
  more["container"]["width"] = more["container"]["depth"] = 0.05;
  const json bigger = parseBody(estimate(c, more));
  EXPECT_EQ(bigger["element_spheres"], 80 * 8);
  EXPECT_DOUBLE_EQ(bigger["memory_bytes"].get<double>() - small["memory_bytes"].get<double>(), 320 * 600.0);

  // Beyond a cost limit: 200, not accepted, and the row says what POST /api/jobs would refuse it with.
  json endless = smallJob();
  endless["vibration"]["cycles"] = 2000;
  const json refused = parseBody(estimate(c, endless));
  EXPECT_EQ(refused["accepted"], false) << refused.dump();
  const json steps = limitRow(refused, "sphere_steps");
  EXPECT_EQ(steps["exceeded"], true);
  EXPECT_EQ(steps["field"], "vibration.cycles");
  auto posted = c.Post("/api/jobs", endless.dump(), "application/json");
  ASSERT_TRUE(posted);
  ASSERT_EQ(posted->status, 400);
  EXPECT_EQ(json::parse(posted->body)["error"], steps["error"]);

  // Beyond the particle limit: the count is weighed, the rest is not (no particles are inserted for it).
  json crowd = smallJob();
  crowd["particle"]["count"] = 5000;
  const json many = parseBody(estimate(c, crowd));
  EXPECT_EQ(many["accepted"], false);
  EXPECT_EQ(limitRow(many, "particles")["exceeded"], true);
  EXPECT_EQ(limitRow(many, "particles")["field"], "particle.count");
  EXPECT_NE(limitRow(many, "particles")["error"].get<std::string>().find("--max-particles"), std::string::npos);
  EXPECT_EQ(many["element_spheres"], 5000 * 8);
  EXPECT_TRUE(many["memory_bytes"].is_null());
  EXPECT_TRUE(many["wall_time"].is_null());
  EXPECT_TRUE(limitRow(many, "memory_bytes").is_null());

  // An invalid job: the same 400 as POST /api/jobs, field for field.
  json bad = smallJob();
  bad["vibration"]["frequency"] = -50;
  bad["particle"]["spheres_per_edge"] = 0;
  auto invalid = estimate(c, bad);
  auto invalid_post = c.Post("/api/jobs", bad.dump(), "application/json");
  ASSERT_TRUE(invalid);
  ASSERT_TRUE(invalid_post);
  EXPECT_EQ(invalid->status, 400);
  EXPECT_EQ(json::parse(invalid->body), json::parse(invalid_post->body));
  EXPECT_GE(json::parse(invalid->body)["errors"].size(), 2u);
  auto syntax = c.Post("/api/jobs/estimate", "{\"particle\": ", "application/json");
  ASSERT_TRUE(syntax);
  EXPECT_EQ(syntax->status, 400);
  const json bodies = parseBody(estimate(c, json::parse(R"({"duration": 0.1, "bodies": [
    {"shape": {"type": "sphere", "radius": 0.005}, "position": [0, 0, 0.01]}]})")));
  EXPECT_EQ(bodies["field"], "bodies");

  // Nothing was stored: no job, no folder.
  EXPECT_EQ(parseBody(c.Get("/api/jobs"))["jobs"].size(), 0u);
  EXPECT_TRUE(fs::is_empty(data_ / "jobs"));
}

TEST_F(ServerEstimate, EstimateIsGuardedAsASubmission) {
  ServerProcess server(data_);
  ASSERT_TRUE(server.listening());
  const std::string port = std::to_string(server.port());
  const std::string job = smallJob().dump();
  auto c = server.client();
  auto ask = [&](const httplib::Headers& headers, const std::string& type) {
    auto r = c.Post("/api/jobs/estimate", headers, job, type);
    return r ? std::make_pair(r->status, parseBody(r)) : std::make_pair(0, json());
  };
  auto [status, body] = ask({{"Origin", "http://evil.example"}}, "text/plain");
  EXPECT_EQ(status, 403);
  EXPECT_EQ(body.value("field", ""), "Origin");
  std::tie(status, body) = ask({{"Origin", "http://evil.example"}}, "application/json");
  EXPECT_EQ(status, 403);
  std::tie(status, body) = ask({}, "text/plain");
  EXPECT_EQ(status, 415);
  EXPECT_EQ(body.value("field", ""), "Content-Type");
  std::tie(status, body) = ask({{"Host", "evil.example:" + port}}, "application/json");
  EXPECT_EQ(status, 403);
  EXPECT_EQ(body.value("field", ""), "Host");
  std::tie(status, body) = ask({{"Origin", "http://127.0.0.1:" + port}}, "application/json");
  EXPECT_EQ(status, 200) << body.dump();

  // With a token, the estimate needs it as every /api call but health does.
  ServerProcess guarded(data_.parent_path() / "guarded", {"--token", "estimate-token"});
  ASSERT_TRUE(guarded.listening());
  auto g = guarded.client();
  auto without = g.Post("/api/jobs/estimate", job, "application/json");
  ASSERT_TRUE(without);
  EXPECT_EQ(without->status, 401);
  auto with = g.Post("/api/jobs/estimate", {{"Authorization", "Bearer estimate-token"}}, job, "application/json");
  ASSERT_TRUE(with);
  EXPECT_EQ(with->status, 200);
  auto defaults = g.Get("/api/defaults");
  ASSERT_TRUE(defaults);
  EXPECT_EQ(defaults->status, 401);
}

}  // namespace
