// The server's access rules: loopback unless a bearer token is set, then the token on every /api call but health.
#include <gtest/gtest.h>

#include "server_support.hpp"

namespace {

using namespace server_support;

class ServerSecurity : public ::testing::Test {
 protected:
  void SetUp() override { data_ = freshFolder("cubepack-server-security") / "data"; }
  void TearDown() override { fs::remove_all(data_.parent_path()); }
  fs::path data_;
};

TEST_F(ServerSecurity, NonLoopbackBindWithoutTokenRefusesToStart) {
  ServerProcess server(data_, {"--host", "0.0.0.0"}, {"CUBEPACK_TOKEN="});
  EXPECT_FALSE(server.listening());
  ASSERT_TRUE(server.exitCode().has_value());
  EXPECT_EQ(*server.exitCode(), 2);
  bool explained = false;
  for (const auto& line : server.logLines())
    if (line.value("event", "") == "refused" && line.value("error", "").find("--token") != std::string::npos)
      explained = true;
  EXPECT_TRUE(explained);
}

TEST_F(ServerSecurity, WithATokenEveryApiCallButHealthNeedsIt) {
  ServerProcess server(data_, {"--host", "0.0.0.0", "--token", "s3cret-token"});
  ASSERT_TRUE(server.listening());
  auto c = server.client();
  auto health = c.Get("/api/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  for (const httplib::Headers& headers :
       {httplib::Headers{}, httplib::Headers{{"Authorization", "Bearer wrong"}},
        httplib::Headers{{"Authorization", "Bearer s3cret-toke"}}, httplib::Headers{{"Authorization", "s3cret-token"}},
        httplib::Headers{{"Authorization", "Basic czNjcmV0LXRva2Vu"}}}) {
    for (const char* path : {"/api/jobs", "/api/openapi.json", "/api/jobs/00000000-0000-4000-8000-000000000000"}) {
      auto r = c.Get(path, headers);
      ASSERT_TRUE(r);
      EXPECT_EQ(r->status, 401) << path;
      EXPECT_EQ(r->get_header_value("WWW-Authenticate"), "Bearer");
      EXPECT_TRUE(parseBody(r)["error"].is_string());
    }
    auto post = c.Post("/api/jobs", headers, smallJob().dump(), "application/json");
    ASSERT_TRUE(post);
    EXPECT_EQ(post->status, 401);
  }
  const httplib::Headers good = {{"Authorization", "Bearer s3cret-token"}};
  auto jobs = c.Get("/api/jobs", good);
  ASSERT_TRUE(jobs);
  EXPECT_EQ(jobs->status, 200);
  EXPECT_EQ(parseBody(jobs)["jobs"].size(), 0u);  // no unauthorised submission got through
}

TEST_F(ServerSecurity, TokenFromTheEnvironment) {
  ServerProcess server(data_, {"--host", "0.0.0.0"}, {"CUBEPACK_TOKEN=from-env"});
  ASSERT_TRUE(server.listening());
  auto c = server.client();
  auto without = c.Get("/api/jobs");
  ASSERT_TRUE(without);
  EXPECT_EQ(without->status, 401);
  auto with = c.Get("/api/jobs", {{"Authorization", "Bearer from-env"}});
  ASSERT_TRUE(with);
  EXPECT_EQ(with->status, 200);
}

}  // namespace
