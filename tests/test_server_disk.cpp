// The data folder fills up while jobs run: on a small tmpfs mounted by the test, a job that cannot write its
// checkpoint fails with an error that says so, keeps its previous checkpoint, leaves every earlier job's
// files as they were; the store keeps what it cannot write in memory and refuses new jobs with 507; the
// server keeps answering; and once space is freed the job is resumed through the API to the same result,
// bit for bit, as a run without a break.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <cerrno>
#include <cstring>
#include <map>

#include "cli_support.hpp"
#include "cubepack/io/checkpoint_file.hpp"
#include "cubepack/io/result_file.hpp"
#include "server_support.hpp"

namespace {

using namespace server_support;

/// A job of a few seconds that writes no snapshots during the vibration and small pictures.
json diskJob(int cycles, int cubes = 30) {
  json job = smallJob();
  job["name"] = "disk";
  job["particle"]["count"] = cubes;
  job["vibration"]["cycles"] = cycles;
  job["output"]["checkpoint_every"] = 0.05;
  job["output"]["snapshots_every_cycles"] = 0;
  job["output"]["png"] = {{"width", 64}, {"height", 48}};
  return job;
}

/// Every file of a folder with its bytes.
std::map<std::string, std::string> filesOf(const fs::path& folder) {
  std::map<std::string, std::string> out;
  for (const auto& entry : fs::directory_iterator(folder)) out[entry.path().filename().string()] = readText(entry.path());
  return out;
}

/// A file that takes the space of its filesystem.
class Filler {
 public:
  explicit Filler(const fs::path& path) : path_(path) { fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644); }
  ~Filler() {
    if (fd_ >= 0) ::close(fd_);
  }
  /// Write until the filesystem is full; returns the file's size.
  off_t fill() {
    std::vector<char> chunk(64 * 1024, 'x');
    for (std::size_t size = chunk.size(); size >= 512; size /= 2)
      while (::write(fd_, chunk.data(), size) == static_cast<ssize_t>(size)) {
      }
    return ::lseek(fd_, 0, SEEK_END);
  }
  /// Give back the last `bytes` of the file.
  void leave(off_t bytes) {
    const off_t size = ::lseek(fd_, 0, SEEK_END);
    ASSERT_EQ(::ftruncate(fd_, std::max<off_t>(0, size - bytes)), 0);
    ::lseek(fd_, 0, SEEK_END);
  }
  void remove() {
    ::close(fd_);
    fd_ = -1;
    fs::remove(path_);
  }

 private:
  fs::path path_;
  int fd_ = -1;
};

class ServerDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    work_ = freshFolder("cubepack-server-disk");
    disk_ = work_ / "disk";
    fs::create_directories(disk_);
    if (::mount("tmpfs", disk_.c_str(), "tmpfs", 0, "size=6m") != 0) {
      const std::string why = std::strerror(errno);
      fs::remove_all(work_);
      GTEST_SKIP() << "cannot mount a tmpfs for the full-disk test (" << why
                   << "; it needs root or CAP_SYS_ADMIN): skipped";
    }
    mounted_ = true;
  }
  void TearDown() override {
    if (mounted_) ::umount2(disk_.c_str(), MNT_DETACH);
    fs::remove_all(work_);
  }
  fs::path work_, disk_;
  bool mounted_ = false;
};

TEST_F(ServerDisk, AFullDiskFailsTheJobSaysSoLosesNothingAndTheJobResumesToTheSameResult) {
  // The reference: the job run through without interruption, on the big disk.
  const json job = diskJob(8);
  { std::ofstream(work_ / "job.json") << job.dump(); }
  const auto reference = cli_support::runIn(work_, CUBEPACK_BINARY, "run job.json --out reference");
  ASSERT_EQ(reference.code, 0) << reference.err;

  const fs::path data = disk_ / "data";
  ServerProcess server(data, {"--workers", "1"});
  ASSERT_TRUE(server.listening());
  auto c = server.client();

  // An earlier job, finished before the disk fills.
  auto posted = c.Post("/api/jobs", diskJob(1, 20).dump(), "application/json");
  ASSERT_TRUE(posted);
  ASSERT_EQ(posted->status, 201) << posted->body;
  const std::string earlier = parseBody(posted).value("id", "");
  ASSERT_EQ(waitForStatus(c, earlier, {"done", "failed", "cancelled"})["status"], "done");
  const auto earlier_files = filesOf(data / "jobs" / earlier);

  // The job runs; once it has checkpointed in the vibration, the disk is filled but for a few KiB: the
  // progress rows still fit, the next checkpoint does not.
  const std::string id = submit(c, job);
  ASSERT_FALSE(id.empty());
  const fs::path folder = data / "jobs" / id;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
  while (cli_support::checkpointPhase(folder) != cubepack::Phase::Vibrate && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(cli_support::checkpointPhase(folder), cubepack::Phase::Vibrate);
  Filler filler(disk_ / "filler");
  filler.fill();
  filler.leave(24 * 1024);

  const json failed = waitForStatus(c, id, {"failed", "done", "cancelled"});
  ASSERT_EQ(failed["status"], "failed") << failed.dump();
  const std::string error = failed.value("error", "");
  std::cout << "the job's error: " << error << "\n";
  EXPECT_NE(error.find("no space left on device writing checkpoint.h5"), std::string::npos) << error;
  EXPECT_NE(error.find("/api/jobs/" + id + "/resume"), std::string::npos) << error;
  bool logged = false;
  for (const auto& line : server.logLines())
    logged = logged || (line.value("id", "") == id && line.value("disk_full", false));
  EXPECT_TRUE(logged);

  // The previous checkpoint is whole and nothing half-written is left beside it.
  EXPECT_FALSE(fs::exists(folder / "checkpoint.h5.tmp"));
  const cubepack::Checkpoint kept = cubepack::readCheckpoint(folder / "checkpoint.h5");
  EXPECT_EQ(kept.protocol.phase, cubepack::Phase::Vibrate);
  EXPECT_EQ(filesOf(data / "jobs" / earlier), earlier_files) << "an earlier job's files changed";

  // Now the disk is full to the last byte: the store cannot take a new job, the server still answers.
  filler.fill();
  auto refused = c.Post("/api/jobs", diskJob(2).dump(), "application/json");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 507) << refused->body;
  EXPECT_NE(parseBody(refused).value("error", "").find("disk is full"), std::string::npos) << refused->body;
  auto resume_full = c.Post("/api/jobs/" + id + "/resume");
  ASSERT_TRUE(resume_full);
  EXPECT_TRUE(resume_full->status == 507 || resume_full->status == 202) << resume_full->body;
  if (resume_full->status == 202) {  // the store had room for the change: the job fails again at its first write
    EXPECT_EQ(waitForStatus(c, id, {"failed", "done"})["status"], "failed");
  }
  auto health = c.Get("/api/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  auto list = parseBody(c.Get("/api/jobs"));
  ASSERT_EQ(list["jobs"].size(), 2u);
  EXPECT_EQ(list["jobs"][0]["status"], "failed");
  EXPECT_EQ(list["jobs"][1]["status"], "done");

  // Space is freed: the job resumes from its checkpoint and ends as the uninterrupted run did.
  filler.remove();
  auto resumed = c.Post("/api/jobs/" + id + "/resume");
  ASSERT_TRUE(resumed);
  ASSERT_EQ(resumed->status, 202) << resumed->body;
  EXPECT_TRUE(parseBody(resumed)["error"].is_null());
  const json done = waitForStatus(c, id, {"done", "failed", "cancelled"});
  ASSERT_EQ(done["status"], "done") << done.dump();
  EXPECT_EQ(readText(folder / "series.csv"), readText(work_ / "reference" / "series.csv"));
  const cubepack::ResultFile a = cubepack::readResultFile(work_ / "reference" / "result.h5");
  const cubepack::ResultFile b = cubepack::readResultFile(folder / "result.h5");
  ASSERT_EQ(a.snapshot.bodyCount(), b.snapshot.bodyCount());
  EXPECT_EQ(a.snapshot.time, b.snapshot.time);
  EXPECT_EQ(0, std::memcmp(a.snapshot.position.data(), b.snapshot.position.data(),
                           a.snapshot.position.size() * sizeof a.snapshot.position[0]));
  EXPECT_EQ(0, std::memcmp(a.snapshot.velocity.data(), b.snapshot.velocity.data(),
                           a.snapshot.velocity.size() * sizeof a.snapshot.velocity[0]));
  auto again = c.Post("/api/jobs/" + id + "/resume");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 409);  // done: nothing to resume

  // The database is consistent: a server started again on it finds both jobs done.
  EXPECT_EQ(server.stop(SIGTERM), 0);
  ServerProcess after(data, {"--workers", "1"});
  ASSERT_TRUE(after.listening());
  auto c2 = after.client();
  const auto jobs = parseBody(c2.Get("/api/jobs"))["jobs"];
  ASSERT_EQ(jobs.size(), 2u);
  for (const auto& j : jobs) EXPECT_EQ(j["status"], "done") << j["id"];
}

}  // namespace
