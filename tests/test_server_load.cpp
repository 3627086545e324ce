// Fifty clients at once for up to a minute on loopback: submitting, listing, reading jobs, following progress
// streams and downloading files. No answer is a server error (5xx) or missing; the listing's latency is
// measured and its p99 printed.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <mutex>

#include "server_support.hpp"

namespace {

using namespace server_support;
using Clock = std::chrono::steady_clock;

constexpr int kClients = 50;
constexpr auto kDuration = std::chrono::seconds(60);
constexpr int kOperationsPerClient = 400;  // the bound on count, whichever comes first
constexpr int kSubmissionsPerClient = 2;

json loadJob(int seed) {
  json job = smallJob();
  job["name"] = "load-" + std::to_string(seed);
  job["seed"] = seed;
  job["particle"]["count"] = 30;
  job["vibration"]["cycles"] = 1;
  job["output"]["snapshots_every_cycles"] = 0;
  job["output"]["png"] = {{"width", 32}, {"height", 24}};
  return job;
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const auto at = static_cast<std::size_t>(p * static_cast<double>(values.size() - 1) + 0.5);
  return values[std::min(at, values.size() - 1)];
}

TEST(ServerLoad, FiftyClientsSubmitListStreamAndDownloadForAMinuteWithoutServerErrorsSlow) {
  const fs::path data = freshFolder("cubepack-server-load") / "data";
  ServerProcess server(data, {"--workers", "1", "--max-queued", "1000"});
  ASSERT_TRUE(server.listening());

  std::mutex mutex;
  std::vector<double> list_seconds;
  std::vector<std::string> problems;
  std::map<std::string, int> operations;
  std::atomic<int> answered{0};
  const auto end = Clock::now() + kDuration;

  auto client = [&](int index) {
    std::mt19937 random(static_cast<unsigned>(index) * 7919u + 1u);
    httplib::Client c("127.0.0.1", server.port());
    c.set_keep_alive(index % 2 == 0);  // half keep their connection, half open one per request
    c.set_read_timeout(30, 0);
    c.set_connection_timeout(5, 0);
    int submitted = 0;
    std::vector<json> known;  // the jobs of the latest listing
    auto note = [&](const std::string& what, const httplib::Result& r, bool client_fault_ok) {
      std::lock_guard lock(mutex);
      ++operations[what];
      if (!r) problems.push_back(what + ": no answer (" + httplib::to_string(r.error()) + ")");
      else if (r->status >= 500 || (r->status >= 400 && !client_fault_ok))
        problems.push_back(what + ": " + std::to_string(r->status) + " " + r->body.substr(0, 200));
      else ++answered;
    };
    for (int n = 0; n < kOperationsPerClient && Clock::now() < end; ++n) {
      const int pick = static_cast<int>(random() % 100);
      if (pick < 40 || known.empty()) {
        const auto start = Clock::now();
        auto r = c.Get("/api/jobs");
        const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
        note("list", r, false);
        if (r && r->status == 200) {
          const json list = parseBody(r);
          known.assign(list["jobs"].begin(), list["jobs"].end());
          std::lock_guard lock(mutex);
          list_seconds.push_back(seconds);
        }
        if (submitted < kSubmissionsPerClient && random() % 4 == 0) {
          auto posted = c.Post("/api/jobs", loadJob(1 + index % 5).dump(), "application/json");
          note("submit", posted, false);
          ++submitted;
        }
        continue;
      }
      const json& job = known[random() % known.size()];
      const std::string self = "/api/jobs/" + job["id"].get<std::string>();
      if (pick < 60) {
        note("get", c.Get(self), false);
      } else if (pick < 75) {
        // Follow the stream for a while (to its end for a finished job), then hang up. Not of a queued job:
        // its NDJSON stream is silent until it runs (NDJSON has no heartbeat), so a client would time out.
        if (job["status"] == "queued") continue;
        const auto stop = Clock::now() + std::chrono::milliseconds(200 + random() % 1500);
        const bool sse = random() % 2 == 0;
        httplib::Headers headers;
        if (sse) headers.emplace("Accept", "text/event-stream");
        auto r = c.Get(self + "/progress", headers, [&](const char*, std::size_t) { return Clock::now() < stop; });
        // A stream the client hung up on ends without an answer object: that is the client's doing.
        if (r || r.error() != httplib::Error::Canceled) note(sse ? "stream-sse" : "stream-ndjson", r, false);
        else {
          std::lock_guard lock(mutex);
          ++operations[sse ? "stream-sse" : "stream-ndjson"];
        }
      } else if (pick < 92) {
        if (job["files"].empty()) continue;
        const json& file = job["files"][random() % job["files"].size()];
        httplib::Headers headers;
        if (random() % 3 == 0) headers.emplace("Range", "bytes=0-99");
        // A file listed a moment ago may be rewritten meanwhile, never gone: 404 would be the server's fault.
        note("download", c.Get(file["url"].get<std::string>(), headers), false);
      } else if (pick < 96) {
        note("files", c.Get(self + "/files/"), false);
      } else {
        // Cancelling a job that has finished meanwhile is a 409: the client's doing.
        note("cancel", c.Delete(self), true);
      }
    }
  };
  std::vector<std::thread> clients;
  for (int i = 0; i < kClients; ++i) clients.emplace_back(client, i);
  for (auto& t : clients) t.join();

  std::cout << "load: " << kClients << " clients, " << answered << " answers";
  for (const auto& [what, count] : operations) std::cout << ", " << what << " " << count;
  std::cout << "\nlisting latency over " << list_seconds.size() << " listings: p50 "
            << percentile(list_seconds, 0.5) * 1000 << " ms, p99 " << percentile(list_seconds, 0.99) * 1000
            << " ms, max " << percentile(list_seconds, 1.0) * 1000 << " ms\n";
  for (std::size_t i = 0; i < std::min<std::size_t>(problems.size(), 20); ++i) ADD_FAILURE() << problems[i];
  EXPECT_TRUE(problems.empty()) << problems.size() << " answers were server errors or missing";
  EXPECT_GT(list_seconds.size(), 100u);
  EXPECT_LT(percentile(list_seconds, 0.99), 10.0);  // a bound for a loaded CI machine; the figure is printed
  auto health = server.client().Get("/api/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  server.stop(SIGTERM);
  fs::remove_all(data.parent_path());
}

}  // namespace
