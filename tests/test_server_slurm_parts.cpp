// The pieces of the Slurm executor that need no cluster: reading sbatch's and squeue's answers, the batch
// script, and what a task's state and exit record say became of it.
#include <gtest/gtest.h>

#include <fstream>

#include "cubepack/cluster/batch_script.hpp"
#include "cubepack/cluster/process_runner.hpp"
#include "cubepack/cluster/slurm_client.hpp"
#include "cubepack/cluster/task_outcome.hpp"
#include "support/temp_folder.hpp"

namespace {

using namespace cubepack::cluster;

TEST(SlurmParts, SubmittedIdIsReadFromEitherFormOfSbatchsAnswer) {
  EXPECT_EQ(parseSubmittedId("123\n"), "123");
  EXPECT_EQ(parseSubmittedId("Submitted batch job 4567\n"), "4567");
  EXPECT_EQ(parseSubmittedId("89;cluster-a\n"), "89");
  EXPECT_EQ(parseSubmittedId("sbatch: error: invalid partition\n"), "");
  EXPECT_EQ(parseSubmittedId(""), "");
}

TEST(SlurmParts, QueueLinesGiveEachJobAndArrayTaskItsState) {
  const auto jobs = parseQueue("12_0|RUNNING|None\n12_1|PENDING|JobArrayTaskLimit\n13|CANCELLED by 0|None\nnonsense\n");
  ASSERT_EQ(jobs.size(), 3u);
  EXPECT_EQ(jobs.at("12_0").state, "RUNNING");
  EXPECT_EQ(jobs.at("12_1").reason, "JobArrayTaskLimit");
  EXPECT_EQ(jobs.at("13").state, "CANCELLED");
  EXPECT_TRUE(isActiveState("PENDING"));
  EXPECT_TRUE(isActiveState("COMPLETING"));
  EXPECT_FALSE(isActiveState("FAILED"));
  EXPECT_FALSE(isActiveState("NODE_FAIL"));
}

TEST(SlurmParts, ArrayOptionLimitsTheTasksAtOnce) {
  EXPECT_EQ(arrayOption(4, 2), "--array=0-3%2");
  EXPECT_EQ(arrayOption(1, 0), "--array=0-0");
}

ExitRecord record(int attempts, int failures, std::optional<int> last) { return ExitRecord{attempts, failures, last}; }

TEST(SlurmParts, VerdictFollowsTheExitCodeAndTheState) {
  EXPECT_EQ(taskVerdict("RUNNING", record(1, 0, std::nullopt)), TaskVerdict::Active);
  EXPECT_EQ(taskVerdict("PENDING", record(1, 1, 1)), TaskVerdict::Active) << "requeued: runs again";
  EXPECT_EQ(taskVerdict("COMPLETED", record(1, 0, 0)), TaskVerdict::Done);
  EXPECT_EQ(taskVerdict(std::nullopt, record(2, 0, 0)), TaskVerdict::Done) << "forgotten by Slurm, done by its record";
  EXPECT_EQ(taskVerdict("FAILED", record(1, 0, 2)), TaskVerdict::BadInput);
  EXPECT_EQ(taskVerdict("FAILED", record(1, 1, 1)), TaskVerdict::Retry);
  EXPECT_EQ(taskVerdict("FAILED", record(2, 2, 1)), TaskVerdict::Failed);
  EXPECT_EQ(taskVerdict("FAILED", record(1, 0, std::nullopt)), TaskVerdict::Resume) << "killed: no exit line";
  EXPECT_EQ(taskVerdict("NODE_FAIL", record(1, 0, std::nullopt)), TaskVerdict::Resume);
  EXPECT_EQ(taskVerdict("PREEMPTED", record(1, 0, 143)), TaskVerdict::Resume);
  EXPECT_EQ(taskVerdict("CANCELLED", record(1, 0, 143)), TaskVerdict::Cancelled) << "checkpointed, but cancelled";
  EXPECT_EQ(taskVerdict("CANCELLED", record(0, 0, std::nullopt)), TaskVerdict::Cancelled) << "while pending";
  EXPECT_EQ(taskVerdict(std::nullopt, record(0, 0, std::nullopt)), TaskVerdict::Failed) << "gone without a word";
  EXPECT_EQ(taskVerdict("FAILED", record(kMaxAttempts, 0, std::nullopt)), TaskVerdict::Failed);
}

TEST(SlurmParts, ExitRecordCountsAttemptsAndFailures) {
  test_support::TempFolder dir;
  std::ofstream(dir.path() / kExitRecord) << "started a\nexited 1\nstarted b\nexited 143\nstarted c\n";
  const ExitRecord r = readExitRecord(dir.path());
  EXPECT_EQ(r.attempts, 3);
  EXPECT_EQ(r.failures, 1);
  EXPECT_FALSE(r.last_exit.has_value()) << "the last attempt has not ended";
  EXPECT_EQ(readExitRecord(dir.path() / "none").attempts, 0);
}

TEST(SlurmParts, BatchScriptAsksForTheJobsResourcesAndRunsTheRightTask) {
  test_support::TempFolder dir;
  BatchSettings settings;
  settings.cubepack = dir.path() / "fake-cubepack";
  settings.partition = "short";
  settings.sbatch_options = {"--account=phys"};
  settings.setup_lines = {"export SETUP_RAN=yes"};
  // The stand-in prints its arguments, so the script's choice of task and mode shows.
  std::ofstream(settings.cubepack) << "#!/bin/sh\necho \"args: $* setup=$SETUP_RAN\"\nexit 0\n";
  std::filesystem::permissions(settings.cubepack, std::filesystem::perms::owner_all);
  const auto a = dir.path() / "job 'a'", b = dir.path() / "b";
  std::filesystem::create_directories(a);
  std::filesystem::create_directories(b);
  const std::string script = batchScript(settings, "s", {{a, true, std::nullopt}, {b, false, a / "loose.h5"}}, 3,
                                         dir.path());
  for (const char* line : {"#SBATCH --cpus-per-task=3\n", "#SBATCH --partition=short\n", "#SBATCH --account=phys\n",
                           "#SBATCH --requeue\n", "#SBATCH --open-mode=append\n", "export SETUP_RAN=yes\n"})
    EXPECT_NE(script.find(line), std::string::npos) << line;
  std::ofstream(dir.path() / "s.sh") << script;
  const auto run = [&](const std::string& task) {
    return runProcess({"env", "SLURM_ARRAY_TASK_ID=" + task, "SLURM_CPUS_PER_TASK=3", "bash",
                       (dir.path() / "s.sh").string()});
  };
  EXPECT_EQ(run("0").exit_code, 0);
  EXPECT_EQ(run("1").exit_code, 0);
  std::ifstream log_a(a / kTaskLog), log_b(b / kTaskLog);
  std::string line_a, line_b;
  std::getline(log_a, line_a);
  std::getline(log_b, line_b);
  EXPECT_EQ(line_a, "args: run job.json --out . --threads 3 --pour-only setup=yes");
  EXPECT_EQ(line_b, "args: run job.json --out . --threads 3 --pour-from=" + (a / "loose.h5").string() + " setup=yes");
  const ExitRecord r = readExitRecord(a);
  EXPECT_EQ(r.attempts, 1);
  EXPECT_EQ(r.last_exit, 0);
  // With a checkpoint, the task goes on from it (a pour stays a pour).
  std::ofstream(a / "checkpoint.h5") << "x";
  EXPECT_EQ(run("0").exit_code, 0);
  const std::string tail = logTail(a, 2);
  EXPECT_NE(tail.find("resuming from checkpoint.h5"), std::string::npos) << tail;
  EXPECT_NE(tail.find("args: run --resume . --threads 3 --pour-only"), std::string::npos) << tail;
}

TEST(SlurmParts, ACommandThatCannotStartSaysSo) {
  const ProcessResult r = runProcess({"cubepack-no-such-command"});
  EXPECT_EQ(r.exit_code, 127);
  EXPECT_FALSE(r.err.empty());
  EXPECT_THROW(SlurmClient().submit("/nonexistent.sh", {}), SlurmError);
}

}  // namespace
