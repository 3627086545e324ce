// Durability as a soak: twenty small jobs while the server is killed with SIGKILL again and again — at
// random moments, during a checkpoint write, during start-up recovery — and started again on the same data
// folder. All twenty finish, no job runs twice at once, and each one's series.csv and final state are those
// of an uninterrupted run, bit for bit. A second server on the same data folder refuses to start.
#include <gtest/gtest.h>

#include <cstring>
#include <future>
#include <map>
#include <set>

#include "cli_support.hpp"
#include "cubepack/io/result_file.hpp"
#include "server_support.hpp"

namespace {

using namespace server_support;
using Clock = std::chrono::steady_clock;

constexpr int kVariants = 5;  // seeds 1..5, four jobs of each
constexpr int kJobs = 20;
constexpr int kWorkers = 2;

json soakJob(int seed) {
  json job = smallJob();
  job["name"] = "soak-" + std::to_string(seed);
  job["seed"] = seed;
  job["particle"]["count"] = 30;
  job["vibration"]["cycles"] = 3;
  job["output"]["checkpoint_every"] = 0.02;
  job["output"]["snapshots_every_cycles"] = 0;
  job["output"]["png"] = {{"width", 32}, {"height", 24}};
  return job;
}

template <class T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

class ServerSoak : public ::testing::Test {
 protected:
  void SetUp() override { work_ = freshFolder("cubepack-server-soak"); }
  void TearDown() override { fs::remove_all(work_); }
  fs::path work_;
};

TEST_F(ServerSoak, TwentyJobsThroughTenKillsFinishAsUninterruptedRunsSlow) {
  // The references, run through by `cubepack run`, two at a time.
  std::vector<std::future<cli_support::Outcome>> runs;
  for (int seed = 1; seed <= kVariants; ++seed) {
    { std::ofstream(work_ / ("job-" + std::to_string(seed) + ".json")) << soakJob(seed).dump(); }
    runs.push_back(std::async(std::launch::async, [this, seed] {
      return cli_support::runIn(work_, CUBEPACK_BINARY,
                                "run job-" + std::to_string(seed) + ".json --out reference-" + std::to_string(seed));
    }));
    if (runs.size() % 2 == 0) runs[runs.size() - 2].wait();
  }
  for (auto& r : runs) ASSERT_EQ(r.get().code, 0);

  const fs::path data = work_ / "data";
  const std::vector<std::string> args = {"--workers", std::to_string(kWorkers), "--cores", std::to_string(kWorkers)};
  std::vector<std::string> ids;
  std::map<std::string, int> seed_of;
  std::vector<fs::path> logs;
  std::mt19937 random(20261216);
  int kills = 0, during_startup = 0, during_checkpoint = 0;
  {
    ServerProcess first(data, args);
    ASSERT_TRUE(first.listening());
    logs.push_back(first.logPath());
    auto c = first.client();
    for (int i = 0; i < kJobs; ++i) {
      const int seed = 1 + i % kVariants;
      const std::string id = submit(c, soakJob(seed));
      ASSERT_FALSE(id.empty());
      ids.push_back(id);
      seed_of[id] = seed;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300 + random() % 500));
    first.stop(SIGKILL);
    ++kills;
  }

  auto allDone = [&](const ServerProcess& server) {
    auto c = server.client();
    const json list = parseBody(c.Get("/api/jobs"));
    if (!list.is_object()) return false;
    for (const auto& job : list["jobs"])
      if (job["status"] != "done") return false;
    return list["jobs"].size() == ids.size();
  };

  const auto give_up = Clock::now() + std::chrono::minutes(4);
  for (int round = 0; kills < 12 && Clock::now() < give_up; ++round) {
    const int kind = round % 3;  // 0: during start-up, 1: during a checkpoint write, 2: at a random moment
    ServerProcess server(data, args, {}, /*wait=*/false);
    logs.push_back(server.logPath());
    if (kind == 0) {
      std::this_thread::sleep_for(std::chrono::microseconds(random() % 30000));
      bool listening = false;
      for (const auto& line : server.logLines()) listening = listening || line.value("event", "") == "listening";
      server.stop(SIGKILL);
      ++kills;
      if (!listening) ++during_startup;
      continue;
    }
    ASSERT_TRUE(server.waitForListening());
    if (allDone(server)) break;
    if (kind == 1) {
      // Kill while a checkpoint is being written: its file beside (checkpoint.h5.tmp) exists.
      const auto until = Clock::now() + std::chrono::seconds(5);
      bool caught = false;
      while (!caught && Clock::now() < until) {
        for (const auto& id : ids)
          if (fs::exists(data / "jobs" / id / "checkpoint.h5.tmp")) {
            server.stop(SIGKILL);
            caught = fs::exists(data / "jobs" / id / "checkpoint.h5.tmp");  // still there: killed mid-write
            break;
          }
        if (!caught) std::this_thread::sleep_for(std::chrono::microseconds(200));
        if (server.exitCode()) break;
      }
      if (!server.exitCode()) server.stop(SIGKILL);
      ++kills;
      during_checkpoint += caught;
      continue;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100 + random() % 1500));
    server.stop(SIGKILL);
    ++kills;
  }

  // The last life: no more kills; every job finishes.
  ServerProcess last(data, args);
  ASSERT_TRUE(last.listening());
  logs.push_back(last.logPath());
  auto c = last.client();
  for (const auto& id : ids) {
    const json job = waitForStatus(c, id, {"done", "failed", "cancelled"}, 240);
    EXPECT_EQ(job.value("status", ""), "done") << id << ": " << job.value("error", json()).dump();
  }
  std::cout << kills << " kills with SIGKILL: " << during_startup << " during start-up recovery, " << during_checkpoint
            << " during a checkpoint write, the rest at random moments; " << logs.size() << " server lives\n";
  EXPECT_GE(kills, 10);
  EXPECT_GE(during_startup, 1);
  EXPECT_GE(during_checkpoint, 1);

  // No job ran twice at once: within each life a job starts again only after it stopped, and never more
  // jobs ran than workers; the lives never overlapped (each was dead before the next began, and the data
  // folder's lock forbids it).
  int resumed = 0;
  for (const auto& log : logs) {
    std::set<std::string> running;
    std::istringstream in(readText(log));
    for (std::string text; std::getline(in, text);) {
      const json line = json::parse(text, nullptr, false);
      if (line.is_discarded() || line.value("event", "") != "job") continue;
      const std::string id = line.value("id", ""), status = line.value("status", "");
      if (status == "running") {
        EXPECT_TRUE(running.insert(id).second) << id << " started twice at once in " << log;
        EXPECT_LE(running.size(), static_cast<std::size_t>(kWorkers)) << log;
        resumed += line.value("resume", false);
      } else {
        running.erase(id);
      }
    }
  }
  EXPECT_GT(resumed, 0) << "no job went on from a checkpoint";

  for (const auto& id : ids) {
    const fs::path ref = work_ / ("reference-" + std::to_string(seed_of[id]));
    const fs::path got = data / "jobs" / id;
    EXPECT_EQ(readText(got / "series.csv"), readText(ref / "series.csv")) << id;
    const cubepack::ResultFile a = cubepack::readResultFile(ref / "result.h5");
    const cubepack::ResultFile b = cubepack::readResultFile(got / "result.h5");
    EXPECT_EQ(a.snapshot.time, b.snapshot.time) << id;
    EXPECT_TRUE(sameBits(a.snapshot.position, b.snapshot.position)) << id << " positions";
    EXPECT_TRUE(sameBits(a.snapshot.orientation, b.snapshot.orientation)) << id << " orientations";
    EXPECT_TRUE(sameBits(a.snapshot.velocity, b.snapshot.velocity)) << id << " velocities";
    EXPECT_TRUE(sameBits(a.snapshot.angular_velocity, b.snapshot.angular_velocity)) << id << " angular velocities";
  }
}

TEST_F(ServerSoak, ASecondServerOnTheSameDataFolderRefusesToStart) {
  const fs::path data = work_ / "data";
  ServerProcess first(data);
  ASSERT_TRUE(first.listening());
  ServerProcess second(data);
  EXPECT_FALSE(second.listening());
  ASSERT_TRUE(second.exitCode().has_value());
  EXPECT_EQ(*second.exitCode(), 1);
  bool explained = false;
  for (const auto& line : second.logLines())
    explained = explained || line.value("error", "").find("another cubepack serve") != std::string::npos;
  EXPECT_TRUE(explained);
  first.stop(SIGKILL);
  ServerProcess third(data);  // the lock went with the killed process
  EXPECT_TRUE(third.listening());
}

}  // namespace
