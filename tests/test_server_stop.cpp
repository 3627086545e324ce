// A large job stops promptly, as a person at the page or an operator stopping the service sees it: the runner
// asks for a stop before every time step, so a cancel or a SIGTERM waits for one step (and the checkpoint a
// SIGTERM writes), not for a progress record. Measured on a job of two million element spheres; the times are
// printed. The longest step is one that rebuilds the contact pair list (most of a step's cost at this size: a few
// tenths of a second here), so a cancel reads within a second; a SIGTERM adds the checkpoint's write (about
// 20 MB, synced) and the listener's stop, within two. "Slow": it inserts 2500 cubes twice, and a sanitizer
// build's steps are too slow for the bounds.
#include <gtest/gtest.h>

#include <cstdio>

#include "cli_support.hpp"
#include "server_support.hpp"

namespace {

using namespace server_support;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

class ServerStop : public ::testing::Test {
 protected:
  void SetUp() override { data_ = freshFolder("cubepack-server-stop") / "data"; }
  void TearDown() override { fs::remove_all(data_.parent_path()); }
  fs::path data_;
};

/// 2500 cubes of 8 spheres per edge (1 280 000 element spheres, 740 000 in the contact search) vibrated for
/// 2000 cycles: over the default --max-sphere-steps (about 1.7e12 sphere-steps, days on one core), so the
/// server is started with a higher limit. A checkpoint every 3 s of wall time: the first one is there to be
/// removed by the cancel, which comes before the next is due.
json largeJob(const std::string& name) {
  json job = json::parse(R"({ "threads": 1,
    "particle": { "shape": "cube", "side": 0.01, "spheres_per_edge": 8, "count": 2500 },
    "container": { "type": "box", "width": 0.16, "depth": 0.16 },
    "vibration": { "frequency": 50, "gamma": 2, "cycles": 2000 },
    "output": { "checkpoint_every": 3, "snapshots_every_cycles": 0 } })");
  job["name"] = name;
  return job;
}

const std::vector<std::string> kLargeLimits = {"--workers", "1", "--max-sphere-steps", "1e13"};

/// The step of the last row of the job's series.csv (0 before it has one).
long lastStep(const fs::path& folder) {
  const auto rows = cli_support::lines(cli_support::readText(folder / "series.csv"));
  if (rows.size() < 2) return 0;
  const auto fields = cli_support::fields(rows.back());
  return fields.empty() ? 0 : std::stol(fields[0]);
}

/// Wait until the job runs its time steps (past inserting its particles: series.csv has grown past its first
/// record) and, when `checkpointed`, has written a checkpoint; false after three minutes.
bool waitUntilStepping(httplib::Client& c, const std::string& id, const fs::path& folder, bool checkpointed) {
  const auto deadline = Clock::now() + std::chrono::minutes(3);
  while (Clock::now() < deadline) {
    const json job = parseBody(c.Get("/api/jobs/" + id));
    if (job.value("status", "") == "running" && lastStep(folder) > 0 &&
        (!checkpointed || fs::exists(folder / "checkpoint.h5")))
      return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

TEST_F(ServerStop, LargeJobIsCancelledWithinASecondAndSigtermEndsTheServerWithinTwoSlow) {
  std::string stopped;
  {
    ServerProcess server(data_, kLargeLimits);
    ASSERT_TRUE(server.listening());
    auto c = server.client();

    // (a) A cancel while the job runs: cancelled within a second, its checkpoint gone.
    const std::string cancelled = submit(c, largeJob("large-cancelled"));
    ASSERT_FALSE(cancelled.empty());
    const fs::path folder = data_ / "jobs" / cancelled;
    ASSERT_TRUE(waitUntilStepping(c, cancelled, folder, true));
    const auto checkpoint_bytes = fs::file_size(folder / "checkpoint.h5");
    const auto asked = Clock::now();
    auto answer = c.Delete("/api/jobs/" + cancelled);
    ASSERT_TRUE(answer);
    EXPECT_EQ(answer->status, 202) << answer->body;
    const double answered = since(asked);
    json job;
    while (since(asked) < 10) {
      job = parseBody(c.Get("/api/jobs/" + cancelled));
      if (job.value("status", "") == "cancelled") break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    const double cancel_time = since(asked);
    ASSERT_EQ(job.value("status", ""), "cancelled") << job.dump();
    std::printf("cancel: at step %ld, with a checkpoint of %.1f MB; DELETE answered in %.3f s, the job read cancelled "
                "%.3f s after it was sent\n",
                lastStep(folder), static_cast<double>(checkpoint_bytes) / 1e6, answered, cancel_time);
    EXPECT_LT(cancel_time, 1.0);
    EXPECT_FALSE(fs::exists(folder / "checkpoint.h5")) << "a cancelled job keeps no checkpoint";

    // (b) SIGTERM while the next large job runs: the server checkpoints it and exits within two seconds.
    stopped = submit(c, largeJob("large-stopped"));
    ASSERT_FALSE(stopped.empty());
    ASSERT_TRUE(waitUntilStepping(c, stopped, data_ / "jobs" / stopped, false));
    const auto signalled = Clock::now();
    EXPECT_EQ(server.stop(SIGTERM), 0);
    const double exit_time = since(signalled);
    std::printf("SIGTERM: the server exited %.3f s after the signal, the running job checkpointed\n", exit_time);
    EXPECT_LT(exit_time, 2.0);
    EXPECT_TRUE(fs::exists(data_ / "jobs" / stopped / "checkpoint.h5"));
  }

  // Started again, the server queues the stopped job first and runs it on from its checkpoint.
  ServerProcess again(data_, kLargeLimits);
  ASSERT_TRUE(again.listening());
  json recovered;
  for (const auto& line : again.logLines())
    if (line.value("event", "") == "recovered") recovered = line;
  ASSERT_TRUE(recovered.is_object());
  EXPECT_EQ(recovered["queued"], json::array({stopped}));
  auto c = again.client();
  EXPECT_EQ(waitForStatus(c, stopped, {"running"}, 60)["status"], "running");
  bool resumed = false;
  for (const auto& line : again.logLines())
    resumed = resumed || (line.value("id", "") == stopped && line.value("status", "") == "running" && line.value("resume", false));
  EXPECT_TRUE(resumed) << "the job went on from its checkpoint";
  auto cancel = c.Delete("/api/jobs/" + stopped);
  ASSERT_TRUE(cancel);
  EXPECT_EQ(cancel->status, 202);
}

}  // namespace
