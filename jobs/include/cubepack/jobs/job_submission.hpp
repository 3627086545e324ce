#pragma once
// A submitted job body checked as `cubepack validate` checks a file (the same fields and messages), then
// against the limits that keep one job from taking the machine.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "cubepack/jobs/job_config.hpp"
#include "cubepack/jobs/job_cost.hpp"

namespace cubepack {

struct SubmissionLimits {
  int max_particles = 20000;           ///< particles of one job (-)
  double max_simulated_time = 600;     ///< longest protocol: pour.max_time + vibration + relax.max_time (s)
  std::size_t max_body_bytes = 1 << 20;  ///< request body (bytes)
  // Limits by cost (job_cost.hpp), so that no job within the particle count can take the machine for weeks.
  long max_element_spheres = 5'000'000;  ///< every element sphere of every particle (-)
  double max_memory_bytes = 8e9;         ///< estimated peak memory (bytes)
  double max_sphere_steps = 1e12;        ///< surface spheres x expected steps (-)
};

struct Submission {
  JobConfig config;                    ///< meaningful when `errors` is empty
  nlohmann::json document;             ///< the filled-in job
  std::vector<ConfigError> errors;     ///< in the order `cubepack validate` prints them
  bool ok() const { return errors.empty(); }
};

/// One limit of a server on a job, and the job's value of what it limits.
struct LimitCheck {
  std::string quantity;  ///< "particles", "longest_simulated_time", "element_spheres", "memory_bytes", "sphere_steps"
  std::string flag;      ///< the server's flag that sets the limit, e.g. "--max-particles"
  double value = 0;      ///< the job's: particles, s, element spheres, bytes, sphere-steps
  double limit = 0;      ///< the server's, in the same unit
  std::optional<ConfigError> refusal;  ///< when the value is over the limit: the field to change and why
};

/// A vibrated-packing job weighed against a server's limits, as the server weighs it before taking it.
struct JobAssessment {
  /// The limits weighed, in this order: particles, longest simulated time, element spheres, then, when `cost`
  /// is known, memory and sphere-steps.
  std::vector<LimitCheck> checks;
  /// What the job will cost; none when its particles or element spheres are over their limits, for then its
  /// particles are not inserted to find out.
  std::optional<JobCost> cost;
  /// The refusals of `checks`, in their order: empty when the server takes the job.
  [[nodiscard]] std::vector<ConfigError> refusals() const;
};

/// Weigh a job against `limits`. The element spheres are counted before anything is built (at most n^3 per
/// particle of n spheres per edge), so that a job far beyond the limits costs nothing to refuse.
[[nodiscard]] JobAssessment assessJob(const PackingJobConfig& config, const SubmissionLimits& limits);

/// The limits a vibrated-packing job must keep, each error naming the field to change and the server's flag:
/// assessJob(config, limits).refusals().
[[nodiscard]] std::vector<ConfigError> checkJobLimits(const PackingJobConfig& config, const SubmissionLimits& limits);

/// Parse a submitted job body and refuse explicit-body jobs: the checks of a job before its limits.
[[nodiscard]] Submission parseSubmission(std::string_view body);

/// parseSubmission, then the limits (checkJobLimits).
[[nodiscard]] Submission checkSubmission(std::string_view body, const SubmissionLimits& limits);

}  // namespace cubepack
