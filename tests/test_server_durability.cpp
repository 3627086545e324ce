// A server killed without warning, or stopped with SIGTERM, loses no job: started again on the same data
// folder, queued jobs stay queued and a running one goes on from its checkpoint to the same final state.
#include <gtest/gtest.h>

#include <cstring>

#include "cli_support.hpp"
#include "cubepack/io/checkpoint_file.hpp"
#include "cubepack/io/result_file.hpp"
#include "server_support.hpp"

namespace {

using namespace server_support;

class ServerDurability : public ::testing::Test {
 protected:
  void SetUp() override { data_ = freshFolder("cubepack-server-durability") / "data"; }
  void TearDown() override { fs::remove_all(data_.parent_path()); }
  fs::path data_;
};


template <class T>
std::size_t bitDifferences(const std::vector<T>& a, const std::vector<T>& b) {
  if (a.size() != b.size()) return std::max(a.size(), b.size());
  std::size_t different = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::memcmp(&a[i], &b[i], sizeof(T)) != 0) ++different;  // Eigen fixed-size: the doubles only
  return different;
}

/// The "recovered" log line of a server.
json recoveredLine(const ServerProcess& server) {
  for (const auto& line : server.logLines())
    if (line.value("event", "") == "recovered") return line;
  return nullptr;
}

TEST_F(ServerDurability, KilledServerLosesNoJobAndTheResumedJobEndsAsAnUninterruptedRunSlow) {
  json job = tinyJob();
  job["output"] = {{"checkpoint_every", 0.2}};

  // The reference: the same job run through without interruption by `cubepack run`.
  const fs::path work = data_.parent_path();
  { std::ofstream(work / "job.json") << job.dump(); }
  const auto reference = cli_support::runIn(work, CUBEPACK_BINARY, "run job.json --out reference");
  ASSERT_EQ(reference.code, 0) << reference.err;

  std::string running, queued;
  {
    ServerProcess server(data_, {"--workers", "1"});
    ASSERT_TRUE(server.listening());
    auto c = server.client();
    running = submit(c, job);
    queued = submit(c, smallJob());
    ASSERT_FALSE(running.empty());
    ASSERT_FALSE(queued.empty());
    const fs::path folder = data_ / "jobs" / running;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(3);
    while (cli_support::checkpointPhase(folder) != cubepack::Phase::Vibrate && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ASSERT_EQ(cli_support::checkpointPhase(folder), cubepack::Phase::Vibrate);
    ASSERT_FALSE(fs::exists(folder / "result.h5")) << "the job finished before the server could be killed";
    EXPECT_EQ(server.stop(SIGKILL), -1);
  }

  ServerProcess again(data_, {"--workers", "1"});
  ASSERT_TRUE(again.listening());
  const json recovered = recoveredLine(again);
  ASSERT_TRUE(recovered.is_object());
  EXPECT_EQ(recovered["resumed"], json::array({running}));
  EXPECT_EQ(recovered["queued"], json::array({queued}));
  auto c = again.client();
  EXPECT_EQ(waitForStatus(c, running, {"done", "failed", "cancelled"})["status"], "done");
  EXPECT_EQ(waitForStatus(c, queued, {"done", "failed", "cancelled"})["status"], "done");

  // The stream of the resumed job is its whole series.csv, from the first record.
  auto stream = c.Get("/api/jobs/" + running + "/progress");
  ASSERT_TRUE(stream);
  const auto rows = cli_support::lines(cli_support::readText(data_ / "jobs" / running / "series.csv"));
  EXPECT_EQ(cli_support::lines(stream->body).size(), rows.size() - 1);
  EXPECT_EQ(cli_support::readText(data_ / "jobs" / running / "series.csv"),
            cli_support::readText(work / "reference" / "series.csv"));

  const cubepack::ResultFile ra = cubepack::readResultFile(work / "reference" / "result.h5");
  const cubepack::ResultFile rb = cubepack::readResultFile(data_ / "jobs" / running / "result.h5");
  ASSERT_EQ(ra.snapshot.bodyCount(), 100);
  ASSERT_EQ(rb.snapshot.bodyCount(), 100);
  EXPECT_EQ(ra.snapshot.time, rb.snapshot.time);
  EXPECT_EQ(bitDifferences(ra.snapshot.position, rb.snapshot.position), 0u) << "positions";
  EXPECT_EQ(bitDifferences(ra.snapshot.orientation, rb.snapshot.orientation), 0u) << "orientations";
  EXPECT_EQ(bitDifferences(ra.snapshot.velocity, rb.snapshot.velocity), 0u) << "velocities";
}

TEST_F(ServerDurability, SigtermCheckpointsTheRunningJobWhichGoesOnAtTheNextStart) {
  std::string running, queued;
  {
    ServerProcess server(data_, {"--workers", "1"});
    ASSERT_TRUE(server.listening());
    auto c = server.client();
    running = submit(c, longJob());
    queued = submit(c, smallJob());
    ASSERT_FALSE(running.empty());
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
    while (std::chrono::steady_clock::now() < deadline) {
      const json j = parseBody(c.Get("/api/jobs/" + running));
      if (j.value("status", "") == "running" && j.value("phase", json()).is_string()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_EQ(server.stop(SIGTERM), 0);
    bool stopped = false;
    for (const auto& line : server.logLines()) stopped = stopped || line.value("event", "") == "stopped";
    EXPECT_TRUE(stopped);
  }
  EXPECT_TRUE(fs::exists(data_ / "jobs" / running / "checkpoint.h5"));

  ServerProcess again(data_, {"--workers", "1"});
  ASSERT_TRUE(again.listening());
  const json recovered = recoveredLine(again);
  ASSERT_TRUE(recovered.is_object());
  EXPECT_EQ(recovered["queued"], json::array({running, queued}));  // the checkpointed job first
  auto c = again.client();
  const json resumed = waitForStatus(c, running, {"running"});
  EXPECT_EQ(resumed["status"], "running");
  bool resumed_from_checkpoint = false;
  for (const auto& line : again.logLines())
    if (line.value("id", "") == running && line.value("status", "") == "running" && line.value("resume", false))
      resumed_from_checkpoint = true;
  EXPECT_TRUE(resumed_from_checkpoint);
  auto cancel = c.Delete("/api/jobs/" + running);
  ASSERT_TRUE(cancel);
  EXPECT_EQ(cancel->status, 202);
}

}  // namespace
