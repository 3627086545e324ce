#pragma once
// Runs an explicit-body job: the bodies and walls it lists, for its duration, recording trajectory.csv.
#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include "cubepack/jobs/job_config.hpp"
#include "cubepack/simulation.hpp"

namespace cubepack {

/// A job's world built and checked, ready for step 1.
struct PreparedJob {
  JobConfig config;       ///< the job with `time_step` filled in (s)
  Simulation simulation;  ///< bodies, walls and templates added
  long steps = 0;         ///< ceil(duration / time_step)
  double max_speed = 0;   ///< the speed the automatic time step was chosen for (m/s)
};

/// The result of preparing: the job, or why it cannot run (with the fields to blame).
struct JobPreparation {
  std::optional<PreparedJob> job;
  std::vector<ConfigError> errors;
};

/// Build templates (one per distinct shape), the simulation, its bodies and walls; check the overlaps at
/// the start against `initial_overlap_tolerance`; choose the time step when it is "auto".
[[nodiscard]] JobPreparation prepareExplicitJob(const JobConfig& config);

/// The speed the automatic time step must resolve (m/s): the fastest body, |v| + |w| times its bounding
/// radius, plus the speed gained falling the largest height a body can fall (to the lowest body, or to the
/// nearest upward-facing wall below it), plus the fastest wall; at least 0.1 m/s.
[[nodiscard]] double expectedMaxSpeed(const ExplicitJobConfig& config, const std::vector<double>& bounding_radius);

struct RunSummary {
  long steps = 0;        ///< steps taken
  long records = 0;      ///< records in trajectory.csv
  double wall_time = 0;  ///< (s)
};

/// Write `out_dir`/job.json, then run, writing `out_dir`/trajectory.csv: a record at step 0, every
/// `record.every_steps` steps and at the last step. Throws SimulationError when the state goes non-finite
/// (the records so far stay in the file), std::runtime_error when a file cannot be written.
/// Told after each step: steps done, simulated time (s).
using StepProgress = std::function<void(long steps, double time)>;

RunSummary runExplicitJob(PreparedJob& job, const std::filesystem::path& out_dir, const StepProgress& progress = {});

}  // namespace cubepack
