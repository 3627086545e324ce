// `cubepack run --resume`, run as a user runs it: a vibrated-packing job killed with SIGKILL in the middle and
// resumed from its last checkpoint ends in the same state, bit for bit, as the same job run without a break;
// a folder without a checkpoint, or whose job.json was edited, is not resumed.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cubepack/io/checkpoint_file.hpp"
#include "cubepack/io/result_file.hpp"

#include "cli_support.hpp"
#include "support/temp_folder.hpp"

extern char** environ;

namespace {

using namespace cli_support;
namespace fs = std::filesystem;
using nlohmann::json;

bool sameBits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

template <class Vector>
bool sameBits(const Vector& a, const Vector& b) {
  for (int k = 0; k < a.size(); ++k)
    if (!sameBits(a[k], b[k])) return false;
  return true;
}

bool sameBits(const cubepack::Quat& a, const cubepack::Quat& b) { return sameBits(a.coeffs(), b.coeffs()); }

/// How many of `items` differ in a bit between `a` and `b` (different lengths: all of them).
template <class Item>
std::size_t bitDifferences(const std::vector<Item>& a, const std::vector<Item>& b) {
  if (a.size() != b.size()) return std::max(a.size(), b.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += !sameBits(a[i], b[i]);
  return n;
}

class Resume : public test_support::TempFolderTest {
 protected:
  /// Start `cubepack ARGS` as a child process, its stdout and stderr into `name`.out and `name`.err in the
  /// test's folder; returns its pid.
  pid_t start(const std::vector<std::string>& args, const std::string& name) {
    std::vector<std::string> argv_text{CUBEPACK_BINARY};
    argv_text.insert(argv_text.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_text) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    const std::string out = (dir_ / (name + ".out")).string(), err = (dir_ / (name + ".err")).string();
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid = -1;
    const int failed = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    return failed ? -1 : pid;
  }

  /// Wait for the child and read what it wrote; code is its exit status, or -1 when a signal ended it.
  Outcome finish(pid_t pid, const std::string& name) {
    int status = 0;
    Outcome o;
    if (waitpid(pid, &status, 0) == pid && WIFEXITED(status)) o.code = WEXITSTATUS(status);
    o.out = readText(dir_ / (name + ".out"));
    o.err = readText(dir_ / (name + ".err"));
    return o;
  }

  Outcome cubepack(const std::vector<std::string>& args, const std::string& name) {
    const pid_t pid = start(args, name);
    if (pid < 0) return {};
    return finish(pid, name);
  }

  fs::path write(const std::string& name, const json& job) {
    const auto path = dir_ / name;
    std::ofstream(path) << job.dump(2);
    return path;
  }
};

/// 60 cubes of 10 mm (27 element spheres each) in a 5a x 5a box, 20 cycles at Gamma = 2, f = 50 Hz, a
/// checkpoint every 0.2 s of wall time: a few seconds in all, with many checkpoints on the way.
json smallJob() {
  return {{"name", "resume"},
          {"threads", 1},
          {"particle", {{"count", 60}, {"spheres_per_edge", 3}}},
          {"container", {{"width", 0.05}, {"depth", 0.05}}},
          {"vibration", {{"gamma", 2}, {"frequency", 50}, {"cycles", 20}}},
          {"output", {{"checkpoint_every", 0.2}}}};
}

// Three whole jobs: 26 s in Release, minutes under the sanitizers, so it runs in the Release suite only.
TEST_F(Resume, KilledJobResumedFromItsCheckpointEndsBitForBitSlow) {
  const auto job = write("job.json", smallJob()).string();
  const auto a = dir_ / "a", b = dir_ / "b";

  const auto whole = cubepack({"run", job, "--out", a.string()}, "a");
  ASSERT_EQ(whole.code, 0) << whole.err;

  // The same job, killed without warning once a checkpoint taken while vibrating is on disk.
  const pid_t pid = start({"run", job, "--out", b.string()}, "b");
  ASSERT_GT(pid, 0);
  bool exited = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (cli_support::checkpointPhase(b) != cubepack::Phase::Vibrate) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    if (std::chrono::steady_clock::now() > deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_FALSE(exited) << "the run ended before it could be killed while vibrating";
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  const auto killed = finish(pid, "b");
  EXPECT_EQ(killed.code, -1);
  ASSERT_FALSE(fs::exists(b / "result.h5")) << "the run finished before it was killed";
  ASSERT_FALSE(fs::exists(b / "summary.json"));
  const auto phase = cli_support::checkpointPhase(b);
  ASSERT_TRUE(phase.has_value());
  EXPECT_EQ(*phase, cubepack::Phase::Vibrate);

  // A copy whose checkpoint is nudged (one body 1 um/s faster, one record marked) must show both: the resumed
  // run goes on from the checkpoint, not from the start.
  const auto nudged = dir_ / "nudged";
  fs::copy(b, nudged, fs::copy_options::recursive);
  {
    cubepack::Checkpoint c = cubepack::readCheckpoint(nudged / "checkpoint.h5");
    ASSERT_GT(c.series.size(), 2u);
    c.dynamics.v.at(7).z() += 1e-6;
    c.series[1].density = 0.125;
    cubepack::writeCheckpoint(nudged / "checkpoint.h5", c);
  }

  const auto resumed = cubepack({"run", "--resume", b.string()}, "resumed");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("final density"), std::string::npos) << resumed.out;

  // The final state, bit for bit.
  const cubepack::ResultFile ra = cubepack::readResultFile(a / "result.h5");
  const cubepack::ResultFile rb = cubepack::readResultFile(b / "result.h5");
  const cubepack::Snapshot& sa = ra.snapshot;
  const cubepack::Snapshot& sb = rb.snapshot;
  ASSERT_EQ(sa.bodyCount(), 60);
  ASSERT_EQ(sb.bodyCount(), 60);
  EXPECT_TRUE(sameBits(sa.time, sb.time)) << sa.time << " vs " << sb.time;
  EXPECT_EQ(bitDifferences(sa.position, sb.position), 0u) << "positions";
  EXPECT_EQ(bitDifferences(sa.orientation, sb.orientation), 0u) << "orientations";
  EXPECT_EQ(bitDifferences(sa.velocity, sb.velocity), 0u) << "velocities";
  EXPECT_EQ(bitDifferences(sa.angular_velocity, sb.angular_velocity), 0u) << "angular velocities";
  EXPECT_TRUE(sameBits(sa.container_offset, sb.container_offset));
  EXPECT_EQ(sa.contacts.size(), sb.contacts.size());
  EXPECT_EQ(ra.job_json, rb.job_json);
  EXPECT_EQ(ra.series.size(), rb.series.size());

  // The same files: series.csv holds every record from the first, none twice; the same summary.
  EXPECT_EQ(readText(b / "job.json"), readText(a / "job.json"));
  const std::string series_a = readText(a / "series.csv"), series_b = readText(b / "series.csv");
  EXPECT_GT(lines(series_a).size(), 200u);
  EXPECT_TRUE(series_a == series_b) << "series.csv differs: " << lines(series_a).size() << " vs "
                                    << lines(series_b).size() << " lines";
  EXPECT_EQ(lines(series_b).at(1).rfind("0,0,pour,", 0), 0u) << lines(series_b).at(1);
  EXPECT_EQ(withoutTimings(json::parse(readText(b / "summary.json"))),
            withoutTimings(json::parse(readText(a / "summary.json"))));
  // The snapshot collection: those taken before the checkpoint kept, those after it taken again.
  EXPECT_EQ(readText(b / "packing.pvd"), readText(a / "packing.pvd"));
  EXPECT_EQ(readText(b / "packing.vtu").size(), readText(a / "packing.vtu").size());

  const auto resumed_nudged = cubepack({"run", "--resume", nudged.string()}, "nudged");
  ASSERT_EQ(resumed_nudged.code, 0) << resumed_nudged.err;
  const cubepack::ResultFile rn = cubepack::readResultFile(nudged / "result.h5");
  EXPECT_GT(bitDifferences(sa.position, rn.snapshot.position), 0u) << "the resumed run ignored the checkpoint's state";
  EXPECT_EQ(fields(lines(readText(nudged / "series.csv")).at(2)).at(3), "0.125");
}

TEST_F(Resume, FolderWithoutCheckpointIsRefused) {
  // A folder with the job but no checkpoint (as after a run killed before its first one).
  const auto c = dir_ / "c";
  fs::create_directories(c);
  json job = smallJob();
  job["time_step"] = 1e-5;
  write("c/job.json", job);
  const auto o = cubepack({"run", "--resume", c.string()}, "c");
  EXPECT_TRUE(o.code == 1 || o.code == 2) << o.code;
  EXPECT_NE(o.err.find("checkpoint.h5"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(c / "series.csv"));
  EXPECT_FALSE(fs::exists(c / "result.h5"));

  // A folder that holds nothing.
  const auto none = cubepack({"run", "--resume", (dir_ / "nowhere").string()}, "none");
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.err.find("job.json"), std::string::npos) << none.err;
}

TEST_F(Resume, EditedJobIsRefused) {
  // A finished job with checkpoints on the way, then its job.json edited: the checkpoint belongs to another job.
  // Any finished job will do: a small bed of coarse cubes, one cycle.
  json job = smallJob();
  job["particle"] = {{"count", 20}, {"spheres_per_edge", 2}};
  job["vibration"]["cycles"] = 1;
  job["output"]["checkpoint_every"] = 0.02;
  const auto e = dir_ / "e";
  const auto run = cubepack({"run", write("job-e.json", job).string(), "--out", e.string()}, "e");
  ASSERT_EQ(run.code, 0) << run.err;
  ASSERT_TRUE(fs::exists(e / "checkpoint.h5"));
  json written = json::parse(readText(e / "job.json"));
  written["vibration"]["cycles"] = 2;
  std::ofstream(e / "job.json") << written.dump(2);
  const std::string series_before = readText(e / "series.csv");

  const auto o = cubepack({"run", "--resume", e.string()}, "resumed");
  EXPECT_TRUE(o.code == 1 || o.code == 2) << o.code;
  EXPECT_NE(o.err.find("belongs to another job"), std::string::npos) << o.err;
  EXPECT_EQ(readText(e / "series.csv"), series_before) << "a refused resume must leave the folder as it was";
}

}  // namespace
