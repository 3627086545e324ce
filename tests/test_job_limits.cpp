// Limits by cost, and stops that take effect within a step: the server refuses a job by what it would cost
// (element spheres, memory, sphere-steps), naming the field and the flag; a stop between two progress records
// resumes to the same end as an uninterrupted run; a cancel leaves no checkpoint.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "cubepack/io/result_file.hpp"
#include "cubepack/jobs/job_cost.hpp"
#include "cubepack/jobs/job_submission.hpp"
#include "cubepack/jobs/packing_job_runner.hpp"
#include "cubepack/jobs/result_files.hpp"

namespace cubepack {
namespace {

namespace fs = std::filesystem;

JobConfig tinyJob() {
  const JobParse parse = parseJobConfig(nlohmann::json::parse(R"({
    "name": "tiny", "threads": 1,
    "particle": { "count": 30, "spheres_per_edge": 2 },
    "container": { "width": 0.05, "depth": 0.05 },
    "pour": { "max_time": 0.6, "min_time": 0.05 },
    "vibration": { "frequency": 50, "cycles": 3 },
    "relax": { "min_time": 0.05, "max_time": 0.3 },
    "output": { "snapshots_every_cycles": 0, "checkpoint_every": 0, "png": { "width": 64, "height": 48 } }
  })"));
  EXPECT_TRUE(parse.ok()) << toString(parse.errors.front());
  return parse.config;
}

std::string text(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path folder(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cubepack-limits-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(dir);
  return dir;
}

TEST(JobLimits, ManyElementSpheresAreRefusedBeforeAnythingIsBuilt) {
  JobConfig job = tinyJob();
  job.packing().job.count = 20000;
  job.packing().job.particle.spheres_per_edge = 20;
  const auto errors = checkJobLimits(job.packing(), SubmissionLimits{});
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].field, "particle.spheres_per_edge");
  EXPECT_EQ(errors[0].message,
            "1.6e+08 element spheres (20000 particles) are more than this server's limit of 5e+06 (--max-element-spheres)");
}

TEST(JobLimits, MemoryAndComputeAreEstimatedAndLimited) {
  const JobConfig job = tinyJob();
  const JobCost cost = estimateCost(job.packing());
  EXPECT_EQ(cost.bodies, 30);
  EXPECT_EQ(cost.element_spheres, 30 * 8);
  EXPECT_EQ(cost.surface_spheres, 30 * 8);  // 2 x 2 x 2: every sphere is on the surface
  EXPECT_DOUBLE_EQ(cost.memory_bytes, kProcessBytes + kBytesPerSurfaceSphere * 240);
  EXPECT_GT(cost.time_step, 0);
  // At least the pour's and relaxation's shortest times and the vibration (3 cycles at 50 Hz).
  EXPECT_GT(cost.simulated_time, 0.05 + 0.06 + 0.05);
  EXPECT_DOUBLE_EQ(cost.sphere_steps, cost.steps * 240);
  SubmissionLimits tight;
  tight.max_memory_bytes = 1e8;
  tight.max_sphere_steps = cost.sphere_steps / 2;
  const auto errors = checkJobLimits(job.packing(), tight);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0].field, "particle.count");
  EXPECT_NE(errors[0].message.find("(--max-memory)"), std::string::npos) << errors[0].message;
  EXPECT_EQ(errors[1].field, "vibration.cycles");
  EXPECT_NE(errors[1].message.find("(--max-sphere-steps)"), std::string::npos) << errors[1].message;
  EXPECT_TRUE(checkJobLimits(job.packing(), SubmissionLimits{}).empty());
  // A rate measured on a shared machine: only that it measured one (steps ran, time passed) is testable.
  EXPECT_GT(measureThroughput(job.packing()), 0);
}

TEST(JobLimits, AssessmentWeighsEveryLimitWithTheJobsValue) {
  const JobConfig job = tinyJob();
  const JobAssessment within = assessJob(job.packing(), SubmissionLimits{});
  ASSERT_TRUE(within.cost.has_value());
  ASSERT_EQ(within.checks.size(), 5u);
  const char* quantities[] = {"particles", "longest_simulated_time", "element_spheres", "memory_bytes", "sphere_steps"};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(within.checks[i].quantity, quantities[i]);
    EXPECT_FALSE(within.checks[i].refusal.has_value()) << quantities[i];
  }
  EXPECT_EQ(within.checks[0].value, 30);
  EXPECT_EQ(within.checks[0].limit, 20000);
  EXPECT_EQ(within.checks[1].value, 0.6 + 3 / 50.0 + 0.3);
  EXPECT_EQ(within.checks[2].value, 240);
  EXPECT_EQ(within.checks[3].value, within.cost->memory_bytes);
  EXPECT_EQ(within.checks[4].value, within.cost->sphere_steps);
  EXPECT_TRUE(within.refusals().empty());

  // Over the particle count: nothing is inserted, so memory and compute are not weighed.
  SubmissionLimits few;
  few.max_particles = 10;
  const JobAssessment over = assessJob(job.packing(), few);
  EXPECT_FALSE(over.cost.has_value());
  ASSERT_EQ(over.checks.size(), 3u);
  ASSERT_EQ(over.refusals().size(), 1u);
  EXPECT_EQ(over.refusals()[0].field, "particle.count");
  EXPECT_EQ(over.refusals(), checkJobLimits(job.packing(), few));
}

TEST(JobStop, AStopBetweenRecordsResumesToTheSameEndAsAnUninterruptedRun) {
  const JobConfig job = tinyJob();
  const fs::path whole = folder("whole"), stopped = folder("stopped");
  PackingRunOptions run;
  run.out = whole;
  ASSERT_TRUE(runPackingJob(job, run).finished);

  // Stopped at step 337 of the vibration's records (records fall every ~100 steps), then resumed.
  long asked = 0;
  run.out = stopped;
  run.stop_requested = [&] { return ++asked == 2337; };
  const PackingRunOutcome first = runPackingJob(job, run);
  ASSERT_FALSE(first.finished);
  ASSERT_TRUE(fs::exists(stopped / result_file::kCheckpoint));
  run.stop_requested = {};
  run.resume = true;
  ASSERT_TRUE(runPackingJob(job, run).finished);
  EXPECT_EQ(text(stopped / result_file::kSeries), text(whole / result_file::kSeries));
  const ResultFile a = readResultFile(whole / result_file::kResult), b = readResultFile(stopped / result_file::kResult);
  ASSERT_EQ(a.snapshot.position.size(), b.snapshot.position.size());
  for (std::size_t i = 0; i < a.snapshot.position.size(); ++i) EXPECT_EQ(a.snapshot.position[i], b.snapshot.position[i]);
  fs::remove_all(whole);
  fs::remove_all(stopped);
}

TEST(JobStop, ACancelTakesEffectAtTheNextStepAndLeavesNoCheckpoint) {
  const JobConfig job = tinyJob();
  const fs::path dir = folder("cancelled");
  PackingRunOptions run;
  run.out = dir;
  long asked = 0, after = 0;
  bool cancelled = false;
  run.stop_requested = [&] {
    if (cancelled) ++after;
    return false;
  };
  run.cancel_requested = [&] {
    cancelled = cancelled || ++asked == 1500;
    return cancelled;
  };
  const PackingRunOutcome outcome = runPackingJob(job, run);
  EXPECT_TRUE(outcome.cancelled);
  EXPECT_FALSE(outcome.finished);
  EXPECT_LE(after, 2);  // asked once more at most: no further step was taken
  EXPECT_FALSE(fs::exists(dir / result_file::kCheckpoint));
  EXPECT_TRUE(fs::exists(dir / result_file::kSeries));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cubepack
