// More than a thousand malformed or hostile requests: each gets a 4xx with a JSON message, none creates a job,
// and the server still answers afterwards.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <functional>
#include <future>

#include "server_support.hpp"

namespace {

using namespace server_support;

/// A raw TCP connection to the server, for what an HTTP client library would not send.
class RawConnection {
 public:
  explicit RawConnection(int port) {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<uint16_t>(port));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    timeval timeout{30, 0};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    if (connect(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
      close(fd_);
      fd_ = -1;
    }
  }
  ~RawConnection() {
    if (fd_ >= 0) close(fd_);
  }
  bool send(const std::string& bytes) {
    std::size_t sent = 0;
    while (sent < bytes.size()) {
      const ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) return false;
      sent += static_cast<std::size_t>(n);
    }
    return true;
  }
  /// Everything until the server closes the connection (or has sent the whole of a Content-Length body).
  std::string receive() {
    std::string out;
    char buffer[4096];
    for (;;) {
      const ssize_t n = recv(fd_, buffer, sizeof buffer, 0);
      if (n <= 0) break;
      out.append(buffer, static_cast<std::size_t>(n));
      const auto end = out.find("\r\n\r\n");
      if (end != std::string::npos) {
        const auto at = out.find("Content-Length: ");
        if (at != std::string::npos && at < end &&
            out.size() >= end + 4 + std::stoul(out.substr(at + 16, out.find("\r\n", at) - at - 16)))
          break;
      }
    }
    return out;
  }
  void shutdownWrite() { shutdown(fd_, SHUT_WR); }
  bool ok() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

struct Reply {
  int status = 0;
  std::string body;
};

Reply parseRawReply(const std::string& raw) {
  Reply r;
  if (raw.rfind("HTTP/1.", 0) == 0 && raw.size() > 12) r.status = std::atoi(raw.c_str() + 9);
  const auto end = raw.find("\r\n\r\n");
  if (end != std::string::npos) r.body = raw.substr(end + 4);
  return r;
}

/// Every leaf of a JSON object, as a JSON pointer, with its value.
void leaves(const json& j, const std::string& at, std::vector<std::pair<json::json_pointer, json>>& out) {
  if (j.is_object()) {
    for (const auto& [key, value] : j.items()) leaves(value, at + "/" + key, out);
  } else {
    out.push_back({json::json_pointer(at), j});
  }
}

TEST(ServerHostile, AThousandBadRequestsEachGetA4xxWithAMessage) {
  const fs::path data = freshFolder("cubepack-server-hostile") / "data";
  ServerProcess server(data, {"--max-particles", "5000"});
  ASSERT_TRUE(server.listening());
  auto c = server.client();
  // A real job, so that ids and file names are tried on one; cancelled, so that it leaves the cores to the test.
  const std::string job_id = submit(c, longJob());
  ASSERT_FALSE(job_id.empty());
  ASSERT_TRUE(c.Delete("/api/jobs/" + job_id));
  ASSERT_EQ(waitForStatus(c, job_id, {"cancelled"})["status"], "cancelled");

  struct Hostile {
    std::string what;
    std::function<Reply()> send;
    bool own_connection = false;  ///< sent alongside the others (a server waiting out its read timeout is slow)
  };
  std::vector<Hostile> requests;
  auto viaClient = [&](std::string what, std::function<httplib::Result(httplib::Client&)> call) {
    requests.push_back({std::move(what), [&c, call] {
                          auto r = call(c);
                          return r ? Reply{r->status, r->body} : Reply{};
                        }});
  };
  auto post = [&](std::string what, std::string body) {
    viaClient(std::move(what), [body](httplib::Client& cl) { return cl.Post("/api/jobs", body, "application/json"); });
  };

  // Broken JSON: every prefix of a valid job.
  const std::string valid = tinyJob().dump();
  for (std::size_t n = 0; n < valid.size(); ++n) post("prefix " + std::to_string(n), valid.substr(0, n));
  // Wrong types, NaN and Infinity literals, huge and negative numbers in every field of the filled-in job.
  json filled = parseBody(c.Get("/api/jobs/" + job_id))["job"];
  filled.erase("version");
  std::vector<std::pair<json::json_pointer, json>> fields;
  leaves(filled, "", fields);
  for (const auto& [pointer, value] : fields) {
    std::vector<json> wrong = {json::object(), json::array({json::array()}), json("text")};
    if (value.is_string()) wrong = {json::array(), json::object()};
    if (!value.is_boolean()) wrong.push_back(true);
    for (const json& w : wrong) {
      json bad = filled;
      bad[pointer] = w;
      post("type " + pointer.to_string() + " = " + w.dump(), bad.dump());
    }
    if (value.is_number()) {
      for (const char* literal : {"NaN", "Infinity", "-Infinity", "nan", "1e999", "-1e999"}) {
        json bad = filled;
        bad[pointer] = "@@";
        std::string text = bad.dump();
        text.replace(text.find("\"@@\""), 4, literal);
        post("literal " + pointer.to_string() + " = " + literal, text);
      }
    }
  }
  for (const auto& [field, value] :
       std::vector<std::pair<std::string, json>>{{"/particle/count", -1},         {"/particle/count", 0},
                                                 {"/particle/count", 1e9},        {"/particle/count", 2147483648.0},
                                                 {"/particle/count", 1e300},      {"/particle/count", 3.5},
                                                 {"/particle/count", 5001},       {"/particle/spheres_per_edge", -3},
                                                 {"/particle/spheres_per_edge", 0}, {"/particle/side", -0.01},
                                                 {"/particle/side", 0},           {"/vibration/cycles", -5},
                                                 {"/vibration/cycles", 1e12},     {"/vibration/frequency", 0},
                                                 {"/vibration/frequency", -50},   {"/vibration/gamma", -1},
                                                 {"/container/width", -1},        {"/container/width", 0},
                                                 {"/material/density", -2500},    {"/material/youngs_modulus", 0},
                                                 {"/pour/max_time", 1e9},         {"/relax/max_time", 1e9},
                                                 {"/seed", 1e30},                 {"/threads", -1},
                                                 {"/output/probe_samples", -1},   {"/output/checkpoint_every", -1}}) {
    json bad = tinyJob();
    bad[json::json_pointer(field)] = value;
    post("range " + field + " = " + value.dump(), bad.dump());
  }
  for (const char* section : {"", "/particle", "/container", "/vibration", "/relax", "/pour", "/output", "/material"}) {
    json bad = filled;
    bad[json::json_pointer(std::string(section) + "/no_such_field")] = 1;
    post(std::string("unknown field in ") + section, bad.dump());
  }
  for (const std::string& body : std::vector<std::string>{"[]", "1", "\"job\"", "null", "true", "{}x", "{\"name\": \"a\"}{", "\xff\xfe\x00\x01",
                                 "{\"name\": \"\xc3\x28\"}", std::string(100000, '['), std::string(5000, '{'),
                                 "{\"bodies\": [{\"shape\": {\"type\": \"sphere\", \"radius\": 0.01}}], \"duration\": 1}"})
    post("body " + body.substr(0, 20), body);

  std::string upper_id = job_id;
  for (auto& ch : upper_id) ch = static_cast<char>(std::toupper(ch));
  // File names and ids that try to leave the job folder, or name what is not a result file.
  for (const std::string& name : std::vector<std::string>{"..", "%2e%2e", "..%2fjobs.db", "%2e%2e%2f%2e%2e%2fjobs.db", "..%2F..%2F..%2Fetc%2Fpasswd",
                                 "checkpoint.h5", "loose.h5", "jobs.db", ".", "packing_12345.vtu", "packing_abcd.vtu",
                                 "packing_0001.vtu", "packing.png", "series.csv%00.png", "job.json%2f", "JOB.JSON",
                                 "%252e%252e", "summary.json.bak", "~", "%00", "result.h5%20"}) {
    for (const std::string& id : std::vector<std::string>{job_id, std::string(".."), std::string("%2e%2e"), std::string("not-a-uuid"),
                                 std::string("00000000-0000-4000-8000-000000000000"), upper_id})
      viaClient("file " + id + "/" + name, [id, name](httplib::Client& cl) {
        return cl.Get("/api/jobs/" + id + "/files/" + name);
      });
  }
  for (const std::string& path : std::vector<std::string>{"/api/jobs/../../etc/passwd", "/api/jobs/%2e%2e/files/job.json", "/api/jobs/" + job_id + "/files/../../jobs.db",
                                 "/api/jobs/" + job_id + "/files/%2e%2e/%2e%2e/jobs.db", "/api/jobs/" + job_id + "/files",
                                 "/api/jobs/" + std::string(9000, 'a'), "/api/jobs/" + job_id + "/progress?after=-1",
                                 "/api/jobs/" + job_id + "/progress?after=abc", "/api/jobs/" + job_id + "/progress?after=1e3",
                                 "/api/jobs/" + job_id + "/progress?after=99999999999999999999999",
                                 "/api/jobs/" + std::string(36, '0'), "/api/jobs/" + job_id + "x"})
    viaClient("path " + path.substr(0, 60), [path](httplib::Client& cl) { return cl.Get(path); });
  viaClient("Last-Event-ID text", [&](httplib::Client& cl) {
    return cl.Get("/api/jobs/" + job_id + "/progress", {{"Last-Event-ID", "seven"}});
  });

  // Unknown routes and methods.
  const std::vector<std::string> paths = {"/api", "/api/", "/api/nothing", "/api/jobs/" + job_id + "/nothing",
                                          "/api/jobs/" + job_id + "/files/job.json/more", "/api/health/x",
                                          "/api/jobs//files/job.json", "/api/openapi.yaml", "/index.php",
                                          "/vendor/", "/vendor/../../etc/passwd", "/.env", "/%2e%2e/etc/passwd"};
  for (const auto& path : paths) {
    viaClient("GET " + path, [path](httplib::Client& cl) { return cl.Get(path); });
    viaClient("POST " + path, [path](httplib::Client& cl) { return cl.Post(path, "{}", "application/json"); });
    viaClient("PUT " + path, [path](httplib::Client& cl) { return cl.Put(path, "{}", "application/json"); });
    viaClient("PATCH " + path, [path](httplib::Client& cl) { return cl.Patch(path, "{}", "application/json"); });
    viaClient("DELETE " + path, [path](httplib::Client& cl) { return cl.Delete(path); });
    viaClient("OPTIONS " + path, [path](httplib::Client& cl) { return cl.Options(path); });
  }
  for (const std::string& path : std::vector<std::string>{"/api/jobs", "/api/health", "/api/openapi.json", "/api/jobs/" + job_id,
                                 "/api/jobs/" + job_id + "/progress", "/api/jobs/" + job_id + "/files/job.json"}) {
    if (path != "/api/jobs") viaClient("POST " + path, [path](httplib::Client& cl) { return cl.Post(path, "{}", "application/json"); });
    viaClient("PUT " + path, [path](httplib::Client& cl) { return cl.Put(path, "{}", "application/json"); });
    viaClient("PATCH " + path, [path](httplib::Client& cl) { return cl.Patch(path, "{}", "application/json"); });
    if (path != "/api/jobs/" + job_id) viaClient("DELETE " + path, [path](httplib::Client& cl) { return cl.Delete(path); });
  }

  // What no client library sends: broken request lines and headers, odd methods, lying lengths, slow and
  // vanishing clients, a 50 MB body.
  const int port = server.port();
  auto raw = [&](std::string what, std::string bytes) {
    requests.push_back({std::move(what),
                        [port, bytes] {
                          RawConnection conn(port);
                          if (!conn.ok() || !conn.send(bytes)) return Reply{};
                          return parseRawReply(conn.receive());
                        },
                        true});
  };
  for (const std::string& method : std::vector<std::string>{"BREW", "TRACE", "CONNECT", "G E T", "get", "PROPFIND"})
    raw("method " + method, method + " /api/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  raw("no version", "GET /api/health\r\nConnection: close\r\n\r\n");
  raw("huge header", "GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Long: " + std::string(20000, 'a') + "\r\nConnection: close\r\n\r\n");
  raw("huge URI", "GET /api/" + std::string(20000, 'a') + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  raw("negative length", "POST /api/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: -5\r\nConnection: close\r\n\r\n{}");
  raw("text length", "POST /api/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: abc\r\nConnection: close\r\n\r\n{}");
  raw("broken chunks", "POST /api/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nTransfer-Encoding: chunked\r\nConnection: close\r\n\r\nzz\r\n{}\r\n0\r\n\r\n");
  raw("huge declared length", "POST /api/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 99999999999\r\nConnection: close\r\n\r\n{}");
  requests.push_back({"50 MB body", [&] {
                        auto r = c.Post("/api/jobs", std::string(50 << 20, ' '), "application/json");
                        return r ? Reply{r->status, r->body} : Reply{};
                      }});
  requests.push_back({"slow client, header byte by byte", [port] {
                        RawConnection conn(port);
                        const std::string request = "GET /api/jobs/not-a-job HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
                        for (const char ch : request) {
                          if (!conn.send(std::string(1, ch))) return Reply{};
                          std::this_thread::sleep_for(std::chrono::milliseconds(5));
                        }
                        return parseRawReply(conn.receive());
                      },
                      true});
  // Clients that hang up mid-request get no answer; they only must not harm the server.
  for (int i = 0; i < 20; ++i) {
    RawConnection conn(port);
    conn.send("POST /api/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 100000\r\n\r\n{\"name\": \"half");
  }
  for (int i = 0; i < 5; ++i) {
    RawConnection conn(port);
    conn.send("POST /api/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 1000\r\n\r\n{\"na");
    conn.shutdownWrite();
  }
  for (int i = 0; i < 10; ++i) {
    RawConnection conn(port);
    conn.send("GET /api/jobs/" + job_id + "/progress HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");  // a watcher that leaves
  }

  ASSERT_GE(requests.size(), 1000u);
  std::vector<std::future<Reply>> concurrent(requests.size());
  for (std::size_t i = 0; i < requests.size(); ++i)
    if (requests[i].own_connection) concurrent[i] = std::async(std::launch::async, requests[i].send);
  int accepted = 0;
  for (std::size_t i = 0; i < requests.size(); ++i) {
    const auto& r = requests[i];
    const Reply reply = r.own_connection ? concurrent[i].get() : r.send();
    EXPECT_GE(reply.status, 400) << r.what << ": " << reply.body.substr(0, 200);
    EXPECT_LT(reply.status, 500) << r.what << ": " << reply.body.substr(0, 200);
    const json body = json::parse(reply.body, nullptr, false);
    EXPECT_TRUE(body.is_object() && body["error"].is_string() && !body["error"].get<std::string>().empty())
        << r.what << ": " << reply.body.substr(0, 200);
    if (reply.status >= 200 && reply.status < 300) ++accepted;
  }
  EXPECT_EQ(accepted, 0);

  auto health = c.Get("/api/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  EXPECT_EQ(parseBody(c.Get("/api/jobs"))["jobs"].size(), 1u);  // only the real one
  std::cout << requests.size() << " hostile requests answered\n";
  fs::remove_all(data.parent_path());
}

}  // namespace
