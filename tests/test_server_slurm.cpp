// The Slurm executor against a real one-node Slurm cluster (tests/support/slurm_cluster.hpp): a job submitted
// through `cubepack serve --executor slurm` streams its progress and ends with the files of a local run; a
// study runs as job arrays; cancel; a task killed and requeued (by Slurm before the server asks) resumes from
// its checkpoint once and ends bit for bit; a server killed mid-run takes its Slurm job up again instead of
// submitting it twice; a bad job never reaches sbatch; exit codes 1 (retried once) and 2 (final); a Slurm
// that cannot be reached gives 503.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <set>

#include "cubepack/io/result_file.hpp"
#include "cli_support.hpp"
#include "cubepack/server/progress_record_json.hpp"
#include "server_support.hpp"
#include "support/slurm_cluster.hpp"

namespace {

using namespace server_support;
using cli_support::withoutTimings;

/// The records of a finished NDJSON stream.
std::vector<json> ndjsonRecords(const std::string& body) {
  std::vector<json> out;
  std::istringstream in(body);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(json::parse(line));
  return out;
}

std::size_t countLines(const std::string& text, const std::string& starting) {
  std::size_t n = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) n += line.rfind(starting, 0) == 0;
  return n;
}

class ServerSlurm : public ::testing::Test {
 protected:
  void SetUp() override {
    work_ = freshFolder("cubepack-server-slurm");
    cluster_ = std::make_unique<test_support::SlurmCluster>();
    if (!cluster_->ready()) {
      if (cluster_->why().find("is missing") != std::string::npos) GTEST_SKIP() << cluster_->why();
      FAIL() << cluster_->why();
    }
  }
  void TearDown() override {
    server_.reset();
    cluster_.reset();
    if (!HasFailure()) fs::remove_all(work_);
    else std::cerr << "test files kept in " << work_ << "\n";
  }

  fs::path shared() const { return work_ / "shared"; }
  fs::path scripts() const { return shared() / "slurm"; }

  ServerProcess& startServer(std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"--executor", "slurm", "--shared-dir", shared().string(), "--slurm-poll", "0.3"};
    args.insert(args.end(), extra.begin(), extra.end());
    server_ = std::make_unique<ServerProcess>(work_ / "data", args);
    EXPECT_TRUE(server_->listening()) << readText(server_->logPath());
    return *server_;
  }

  /// The job run by `cubepack run` on this machine, into work/<name>/.
  fs::path localRun(const json& job, const std::string& name) {
    const fs::path folder = work_ / name;
    fs::create_directories(folder);
    { std::ofstream(work_ / (name + ".json")) << job.dump(); }
    const std::string command = std::string(CUBEPACK_BINARY) + " run " + (work_ / (name + ".json")).string() +
                                " --out " + folder.string() + " >/dev/null 2>&1";
    EXPECT_EQ(std::system(command.c_str()), 0);
    return folder;
  }

  /// The files of a job run on Slurm equal those of the same job run here: series and job bit for bit, the
  /// same final state, the same summary but its timings.
  void expectSameRun(const fs::path& slurm, const fs::path& local) {
    EXPECT_EQ(readText(slurm / "job.json"), readText(local / "job.json"));
    EXPECT_FALSE(readText(local / "series.csv").empty());
    EXPECT_TRUE(readText(slurm / "series.csv") == readText(local / "series.csv")) << "series.csv differs";
    EXPECT_EQ(withoutTimings(json::parse(readText(slurm / "summary.json"))),
              withoutTimings(json::parse(readText(local / "summary.json"))));
    const auto a = cubepack::readResultFile(slurm / "result.h5");
    const auto b = cubepack::readResultFile(local / "result.h5");
    ASSERT_EQ(a.snapshot.bodyCount(), b.snapshot.bodyCount());
    EXPECT_EQ(std::memcmp(a.snapshot.position.data(), b.snapshot.position.data(),
                          sizeof(a.snapshot.position[0]) * a.snapshot.position.size()),
              0)
        << "final positions";
    EXPECT_EQ(std::memcmp(a.snapshot.velocity.data(), b.snapshot.velocity.data(),
                          sizeof(a.snapshot.velocity[0]) * a.snapshot.velocity.size()),
              0)
        << "final velocities";
  }

  std::size_t scriptCount() const {
    std::size_t n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(scripts(), ec)) n += e.path().extension() == ".sh";
    return n;
  }

  /// Wait until the job runs and has written `records` progress records (or its checkpoint, if asked).
  json waitRunning(httplib::Client& c, const std::string& id, bool checkpoint = false, double seconds = 120) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    json job;
    while (std::chrono::steady_clock::now() < deadline) {
      job = parseBody(c.Get("/api/jobs/" + id));
      if (job.is_object() && job.value("status", "") == "running" &&
          (checkpoint ? fs::exists(shared() / "jobs" / id / "checkpoint.h5") : job.value("time", 0.0) > 0))
        return job;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return job;
  }

  fs::path work_;
  std::unique_ptr<test_support::SlurmCluster> cluster_;
  std::unique_ptr<ServerProcess> server_;
};

TEST_F(ServerSlurm, JobStreamsItsProgressAndEndsWithTheFilesOfALocalRun) {
  auto c = startServer().client();
  const json job = smallJob();
  const std::string id = submit(c, job);
  ASSERT_FALSE(id.empty());

  auto streamed = c.Get("/api/jobs/" + id + "/progress");
  ASSERT_TRUE(streamed);
  ASSERT_EQ(streamed->status, 200);
  const auto records = ndjsonRecords(streamed->body);
  const json done = waitForStatus(c, id, {"done", "failed", "cancelled"});
  ASSERT_EQ(done["status"], "done") << done.dump(2) << readText(server_->logPath());
  EXPECT_TRUE(done["slurm_job"].is_string());
  EXPECT_EQ(done["progress"], 1.0);
  EXPECT_TRUE(done["loose_density"].is_number());
  EXPECT_EQ(scriptCount(), 1u);

  const fs::path local = localRun(job, "local");
  expectSameRun(shared() / "jobs" / id, local);
  // The stream is the one a local job gives: every record of series.csv, in order, numbered from 0.
  const auto series = cubepack::server::seriesRecordsJson(local / "series.csv");
  ASSERT_FALSE(records.empty());
  std::vector<json> progress;
  for (const auto& r : records)
    if (r.contains("seq")) progress.push_back(r);
  ASSERT_EQ(progress.size(), series.size());
  for (std::size_t i = 0; i < series.size(); ++i) EXPECT_EQ(progress[i], series[i]) << "record " << i;
}

TEST_F(ServerSlurm, StudyRunsItsPoursAndItsMembersAsJobArrays) {
  auto c = startServer({"--workers", "2"}).client();
  json base = smallJob();
  base.erase("name");
  base.erase("seed");
  base["vibration"].erase("gamma");
  const json study = {{"name", "two"}, {"base", base}, {"vary", {{"vibration.gamma", {2, 4}}}}, {"seeds", 1}};
  auto posted = c.Post("/api/studies", study.dump(), "application/json");
  ASSERT_TRUE(posted);
  ASSERT_EQ(posted->status, 201) << posted->body;
  const std::string id = parseBody(posted)["id"];
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(3);
  json s;
  while (std::chrono::steady_clock::now() < deadline) {
    s = parseBody(c.Get("/api/studies/" + id));
    if (s.value("status", "") == "done" || s.value("status", "") == "failed") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  ASSERT_EQ(s["status"], "done") << s.dump(2);
  ASSERT_EQ(s["members"].size(), 2u);
  std::set<std::string> arrays;
  std::set<std::string> tasks;
  for (const auto& m : s["members"]) {
    const json job = parseBody(c.Get("/api/jobs/" + m["job"].get<std::string>()));
    const std::string slurm = job.value("slurm_job", "");
    ASSERT_NE(slurm.find('_'), std::string::npos) << "an array task: " << slurm;
    arrays.insert(slurm.substr(0, slurm.find('_')));
    tasks.insert(slurm.substr(slurm.find('_') + 1));
  }
  EXPECT_EQ(arrays.size(), 1u) << "both members in one array";
  EXPECT_EQ(tasks, (std::set<std::string>{"0", "1"}));
  const json pour = parseBody(c.Get("/api/jobs/" + s["pours"][0]["job"].get<std::string>()));
  EXPECT_EQ(pour.value("slurm_job", "").find('_') != std::string::npos, true) << pour.dump();
  // Two scripts: the pours' array and the members' array, the latter run at most --workers at once.
  EXPECT_EQ(scriptCount(), 2u);
  bool throttled = false;
  for (const auto& e : fs::directory_iterator(scripts()))
    if (e.path().extension() == ".sh" && readText(e.path()).find("members") != std::string::npos) throttled = true;
  EXPECT_TRUE(throttled);
  const std::string log = readText(server_->logPath());
  EXPECT_NE(log.find("%2"), std::string::npos) << "the members' array runs two at once";
}

TEST_F(ServerSlurm, CancelOfARunningJobScancelsIt) {
  auto c = startServer().client();
  const std::string id = submit(c, longJob());
  ASSERT_FALSE(id.empty());
  const json running = waitRunning(c, id);
  ASSERT_EQ(running["status"], "running") << running.dump(2);
  const std::string slurm = running["slurm_job"];
  auto cancelled = c.Delete("/api/jobs/" + id);
  ASSERT_TRUE(cancelled);
  EXPECT_TRUE(cancelled->status == 200 || cancelled->status == 202) << cancelled->status << cancelled->body;
  const json end = waitForStatus(c, id, {"cancelled", "done", "failed"}, 60);
  EXPECT_EQ(end["status"], "cancelled") << end.dump(2);
  EXPECT_TRUE(end["error"].is_null()) << end.dump(2);
  const std::string state = test_support::SlurmCluster::run("squeue --noheader --array --states=all --format=%T --job " + slurm);
  EXPECT_NE(state.find("CANCELLED"), std::string::npos) << state;
  EXPECT_FALSE(fs::exists(shared() / "jobs" / id / "checkpoint.h5")) << "nothing to resume, as a local cancel";
}

/// A folder whose `scontrol` is Slurm's, except that `scontrol requeue` finds its job requeued already, as when
/// Slurm requeues a task after its node failed between two polls of the server: the job is put back in the
/// queue first, then the server's own request (refused by Slurm, the job waiting again) goes through.
fs::path scontrolRequeuedFirst(const fs::path& dir) {
  fs::create_directories(dir);
  const fs::path path = dir / "scontrol";
  std::ofstream(path) << "#!/bin/sh\n"
                         "if [ \"$1\" = requeue ]; then /usr/bin/scontrol requeue \"$2\" >/dev/null 2>&1; fi\n"
                         "exec /usr/bin/scontrol \"$@\"\n";
  fs::permissions(path, fs::perms::owner_all);
  return dir;
}

// Two whole runs of a 20-cycle job (on the cluster, killed and resumed, and here): Release only.
TEST_F(ServerSlurm, TaskKilledAndRequeuedResumesFromItsCheckpointOnceAndEndsBitForBitSlow) {
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "/usr/bin:/bin";
  ::setenv("PATH", (scontrolRequeuedFirst(work_ / "requeued-first").string() + ":" + path).c_str(), 1);
  auto c = startServer().client();
  ::setenv("PATH", path.c_str(), 1);
  json job = smallJob();
  job["name"] = "killed";
  job["vibration"]["cycles"] = 20;
  job["output"]["checkpoint_every"] = 0.5;
  const std::string id = submit(c, job);
  ASSERT_FALSE(id.empty());
  const json running = waitRunning(c, id, true);
  ASSERT_EQ(running["status"], "running") << running.dump(2);
  const std::string slurm = running["slurm_job"];
  // The job's processes (the batch shell and cubepack) die at once, as when its node fails; the server finds
  // the task stopped and asks for its requeue, which Slurm has done already.
  std::istringstream shells(test_support::SlurmCluster::run("scontrol listpids " + slurm + " | awk 'NR>1 {print $1}'"));
  std::vector<pid_t> pids;
  for (pid_t pid = 0; shells >> pid;) {
    std::istringstream children(test_support::SlurmCluster::run("pgrep -P " + std::to_string(pid)));
    for (pid_t child = 0; children >> child;) pids.push_back(child);
    pids.push_back(pid);
  }
  int killed = 0;
  for (const pid_t pid : pids) {
    const std::string name = readText("/proc/" + std::to_string(pid) + "/comm");
    if (name.rfind("bash", 0) == 0 || name.rfind("cubepack", 0) == 0) killed += ::kill(pid, SIGKILL) == 0;
  }
  ASSERT_GE(killed, 2) << "the batch shell and cubepack";
  const json done = waitForStatus(c, id, {"done", "failed", "cancelled"}, 240);
  ASSERT_EQ(done["status"], "done") << done.dump(2) << readText(server_->logPath());
  EXPECT_EQ(done["slurm_job"], slurm) << "requeued, not submitted again";
  EXPECT_EQ(scriptCount(), 1u) << "one sbatch for the job";
  bool refused = false;
  for (const auto& line : server_->logLines()) refused = refused || line.contains("requeue_refused");
  EXPECT_TRUE(refused) << "the server's requeue found the job queued again" << readText(server_->logPath());
  const std::string attempts = readText(shared() / "jobs" / id / "slurm-exit.txt");
  EXPECT_EQ(countLines(attempts, "started"), 2u) << attempts;
  EXPECT_NE(readText(shared() / "jobs" / id / "slurm.log").find("resuming from checkpoint.h5"), std::string::npos)
      << readText(shared() / "jobs" / id / "slurm.log");
  expectSameRun(shared() / "jobs" / id, localRun(job, "local"));
}

TEST_F(ServerSlurm, KilledServerTakesItsSlurmJobUpAgainWithoutSubmittingItTwice) {
  std::string id, slurm;
  {
    auto c = startServer().client();
    id = submit(c, smallJob());
    ASSERT_FALSE(id.empty());
    const json running = waitRunning(c, id);
    ASSERT_EQ(running["status"], "running") << running.dump(2);
    slurm = running["slurm_job"];
    server_->stop(SIGKILL);
  }
  auto c = startServer().client();
  const json done = waitForStatus(c, id, {"done", "failed", "cancelled"}, 180);
  ASSERT_EQ(done["status"], "done") << done.dump(2);
  EXPECT_EQ(done["slurm_job"], slurm);
  EXPECT_EQ(scriptCount(), 1u) << "one sbatch for the job";
  bool attached = false;
  for (const auto& line : server_->logLines())
    if (line.value("event", "") == "recovered")
      for (const auto& a : line["attached"]) attached = attached || a == id;
  EXPECT_TRUE(attached) << readText(server_->logPath());
  const std::string attempts = readText(shared() / "jobs" / id / "slurm-exit.txt");
  EXPECT_EQ(countLines(attempts, "started"), 1u) << attempts;
}

TEST_F(ServerSlurm, BadJobNeverReachesSbatch) {
  auto c = startServer().client();
  json job = smallJob();
  job["particle"]["count"] = -3;
  auto r = c.Post("/api/jobs", job.dump(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400) << r->body;
  std::this_thread::sleep_for(std::chrono::seconds(1));
  EXPECT_EQ(scriptCount(), 0u);
  EXPECT_EQ(test_support::SlurmCluster::run("squeue --noheader --states=all --format=%i"), "");
}

/// A stand-in for cubepack on the nodes that prints a line and exits with `code`.
fs::path fakeCubepack(const fs::path& dir, int code) {
  const fs::path path = dir / ("cubepack-exit-" + std::to_string(code));
  std::ofstream(path) << "#!/bin/sh\necho \"fake cubepack: giving up with exit " << code << "\" >&2\nexit " << code << "\n";
  fs::permissions(path, fs::perms::owner_all);
  return path;
}

TEST_F(ServerSlurm, ExitOneIsTriedOnceMoreThenFailsWithItsLogExitTwoIsFinal) {
  auto c = startServer({"--cubepack-path", fakeCubepack(work_, 1).string()}).client();
  const std::string id = submit(c, smallJob());
  ASSERT_FALSE(id.empty());
  const json failed = waitForStatus(c, id, {"done", "failed", "cancelled"}, 120);
  ASSERT_EQ(failed["status"], "failed") << failed.dump(2);
  EXPECT_NE(failed["error"].get<std::string>().find("giving up with exit 1"), std::string::npos) << failed.dump(2);
  EXPECT_EQ(countLines(readText(shared() / "jobs" / id / "slurm-exit.txt"), "started"), 2u);

  server_.reset();
  auto d = startServer({"--cubepack-path", fakeCubepack(work_, 2).string()}).client();
  const std::string bad = submit(d, smallJob());
  const json refused = waitForStatus(d, bad, {"done", "failed", "cancelled"}, 120);
  ASSERT_EQ(refused["status"], "failed") << refused.dump(2);
  EXPECT_NE(refused["error"].get<std::string>().find("exit 2"), std::string::npos) << refused.dump(2);
  EXPECT_EQ(countLines(readText(shared() / "jobs" / bad / "slurm-exit.txt"), "started"), 1u) << "not retried";
}

// No cluster needed: Slurm's commands find no controller.
TEST(ServerSlurmUnreachable, SubmitGets503WithAClearMessage) {
  const fs::path work = freshFolder("cubepack-server-slurm-down");
  { std::ofstream(work / "slurm.conf") << "ClusterName=none\nSlurmctldHost=localhost\nSlurmctldPort=1\n"; }
  ServerProcess server(work / "data", {"--executor", "slurm", "--shared-dir", (work / "shared").string()},
                       {"SLURM_CONF=" + (work / "slurm.conf").string()});
  ASSERT_TRUE(server.listening()) << readText(server.logPath());
  // The poller finds out first (a Slurm command without a controller takes seconds to give up).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
  bool said = false;
  while (!said && std::chrono::steady_clock::now() < deadline) {
    said = readText(server.logPath()).find("Slurm cannot be reached") != std::string::npos;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  ASSERT_TRUE(said) << readText(server.logPath());
  auto c = server.client();
  auto r = c.Post("/api/jobs", smallJob().dump(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 503) << r->body;
  EXPECT_NE(r->body.find("Slurm cannot be reached"), std::string::npos) << r->body;
  auto list = parseBody(c.Get("/api/jobs"));
  EXPECT_TRUE(list["jobs"].empty()) << "nothing half-queued";
  fs::remove_all(work);
}

}  // namespace
