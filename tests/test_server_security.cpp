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

namespace {

/// The status and body of a request to the server with these headers (Host included when given).
struct Answer {
  int status = 0;
  json body;
  httplib::Headers headers;
};

Answer ask(const ServerProcess& server, const std::string& method, const std::string& path,
           const httplib::Headers& headers, const std::string& body = "", const std::string& type = "") {
  auto c = server.client();
  httplib::Result r = method == "GET"      ? c.Get(path, headers)
                      : method == "POST"   ? c.Post(path, headers, body, type)
                      : method == "DELETE" ? c.Delete(path, headers)
                                           : c.Options(path, headers);
  if (!r) return {};
  return {r->status, json::parse(r->body, nullptr, false), r->headers};
}

class ServerOrigins : public ::testing::Test {
 protected:
  void SetUp() override { data_ = freshFolder("cubepack-server-origins") / "data"; }
  void TearDown() override { fs::remove_all(data_.parent_path()); }
  fs::path data_;
};

TEST_F(ServerOrigins, AnotherSitesPageCanNeitherSubmitNorReadNorPreflight) {
  ServerProcess server(data_);
  ASSERT_TRUE(server.listening());
  const std::string port = std::to_string(server.port());
  const std::string job = smallJob().dump();

  // The "simple" cross-site request a page can make without a preflight: text/plain with the other site's Origin.
  Answer a = ask(server, "POST", "/api/jobs", {{"Origin", "http://evil.example"}}, job, "text/plain");
  EXPECT_EQ(a.status, 403);
  EXPECT_EQ(a.body.value("field", ""), "Origin");
  EXPECT_NE(a.body.value("error", "").find("http://evil.example"), std::string::npos) << a.body.dump();
  a = ask(server, "POST", "/api/jobs", {{"Origin", "http://evil.example"}}, job, "application/json");
  EXPECT_EQ(a.status, 403);
  a = ask(server, "POST", "/api/jobs", {{"Origin", "null"}}, job, "application/json");  // a sandboxed frame
  EXPECT_EQ(a.status, 403);
  // Without an Origin (not a browser) the body must still be JSON.
  a = ask(server, "POST", "/api/jobs", {}, job, "text/plain");
  EXPECT_EQ(a.status, 415);
  EXPECT_EQ(a.body.value("field", ""), "Content-Type");
  a = ask(server, "POST", "/api/jobs", {}, job, "application/x-www-form-urlencoded");
  EXPECT_EQ(a.status, 415);
  // A preflight for anything else is refused, and grants nothing.
  a = ask(server, "OPTIONS", "/api/jobs",
          {{"Origin", "http://evil.example"}, {"Access-Control-Request-Method", "POST"},
           {"Access-Control-Request-Headers", "content-type"}});
  EXPECT_EQ(a.status, 403);
  EXPECT_EQ(a.body.value("field", ""), "Origin");
  EXPECT_EQ(a.headers.count("Access-Control-Allow-Origin"), 0u);
  EXPECT_EQ(parseBody(server.client().Get("/api/jobs"))["jobs"].size(), 0u) << "a refused request made a job";

  // DNS rebinding: a page of evil.example whose name now points at 127.0.0.1 sends Host: evil.example:PORT.
  for (const char* path : {"/api/jobs", "/api/health", "/", "/api/openapi.json"}) {
    a = ask(server, "GET", path, {{"Host", "evil.example:" + port}});
    EXPECT_EQ(a.status, 403) << path;
    EXPECT_EQ(a.body.value("field", ""), "Host") << path;
    EXPECT_NE(a.body.value("error", "").find("--allow-host evil.example"), std::string::npos) << a.body.dump();
  }
  EXPECT_EQ(ask(server, "POST", "/api/jobs", {{"Host", "evil.example:" + port}}, job, "application/json").status, 403);
  EXPECT_EQ(ask(server, "GET", "/api/jobs", {{"Host", "127.0.0.1.evil.example"}}).status, 403);
  EXPECT_EQ(ask(server, "GET", "/api/jobs", {{"Host", "localhost:abc"}}).status, 403);

  // This server's own names and its own page pass.
  for (const std::string& host : std::vector<std::string>{"127.0.0.1:" + port, "localhost:" + port, "LOCALHOST:" + port, "[::1]:" + port,
                                 "127.0.0.2", "localhost"})
    EXPECT_EQ(ask(server, "GET", "/api/jobs", {{"Host", host}}).status, 200) << host;
  a = ask(server, "POST", "/api/jobs", {{"Origin", "http://127.0.0.1:" + port}}, job, "application/json; charset=utf-8");
  EXPECT_EQ(a.status, 201) << a.body.dump();
  const std::string id = a.body.value("id", "");
  a = ask(server, "POST", "/api/jobs", {{"Host", "localhost:" + port}, {"Origin", "http://localhost:" + port}}, job,
          "application/json");
  EXPECT_EQ(a.status, 201) << a.body.dump();
  // Cancelling from another site is refused as well; from the page it works.
  a = ask(server, "DELETE", "/api/jobs/" + id, {{"Origin", "http://evil.example"}});
  EXPECT_EQ(a.status, 403);
  EXPECT_NE(parseBody(server.client().Get("/api/jobs/" + id)).value("status", ""), "cancelled");
  a = ask(server, "DELETE", "/api/jobs/" + id, {{"Origin", "http://127.0.0.1:" + port}});
  EXPECT_TRUE(a.status == 202 || a.status == 409) << a.status;

  // Every refusal is in the log with its reason.
  int refused = 0;
  for (const auto& line : server.logLines()) refused += line.value("event", "") == "refused";
  EXPECT_GE(refused, 12);
}

TEST_F(ServerOrigins, NamesAndOriginsTheServerIsToldOf) {
  ServerProcess server(data_, {"--allow-host", "cubepack.test", "--allow-origin", "http://notebook.test:8888"});
  ASSERT_TRUE(server.listening());
  const std::string port = std::to_string(server.port());
  EXPECT_EQ(ask(server, "GET", "/api/jobs", {{"Host", "cubepack.test:" + port}}).status, 200);
  EXPECT_EQ(ask(server, "GET", "/api/jobs", {{"Host", "other.test:" + port}}).status, 403);

  Answer pre = ask(server, "OPTIONS", "/api/jobs",
                   {{"Origin", "http://notebook.test:8888"}, {"Access-Control-Request-Method", "POST"}});
  EXPECT_EQ(pre.status, 204);
  const auto allow = pre.headers.find("Access-Control-Allow-Origin");
  ASSERT_NE(allow, pre.headers.end());
  EXPECT_EQ(allow->second, "http://notebook.test:8888");
  Answer posted = ask(server, "POST", "/api/jobs", {{"Origin", "http://notebook.test:8888"}}, smallJob().dump(),
                      "application/json");
  EXPECT_EQ(posted.status, 201);
  EXPECT_EQ(posted.headers.count("Access-Control-Allow-Origin"), 1u);
  EXPECT_EQ(ask(server, "POST", "/api/jobs", {{"Origin", "http://notebook.test:9999"}}, smallJob().dump(),
                "application/json").status, 403);
}

TEST_F(ServerOrigins, ATokenServerOnAnotherAddressAcceptsThatAddressAsHost) {
  ServerProcess server(data_, {"--host", "0.0.0.0", "--token", "t0ken"});
  ASSERT_TRUE(server.listening());
  const httplib::Headers token = {{"Authorization", "Bearer t0ken"}};
  auto with = [&](const std::string& host) {
    httplib::Headers h = token;
    h.emplace("Host", host);
    return ask(server, "GET", "/api/jobs", h).status;
  };
  EXPECT_EQ(with("127.0.0.1:" + std::to_string(server.port())), 200);
  EXPECT_EQ(with("evil.example"), 403);
  char name[256] = {};
  ASSERT_EQ(gethostname(name, sizeof name - 1), 0);
  EXPECT_EQ(with(std::string(name) + ":" + std::to_string(server.port())), 200) << "the machine's name";
  // A token and the right Host still do not let another site's page post.
  httplib::Headers h = token;
  h.emplace("Origin", "http://evil.example");
  EXPECT_EQ(ask(server, "POST", "/api/jobs", h, smallJob().dump(), "application/json").status, 403);
}

}  // namespace
