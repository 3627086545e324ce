#pragma once
// A submitted job body checked as `cubepack validate` checks a file (the same fields and messages), then
// against the limits that keep one job from taking the machine.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "cubepack/jobs/job_config.hpp"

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

/// The limits a vibrated-packing job must keep, each error naming the field to change and the server's flag.
[[nodiscard]] std::vector<ConfigError> checkJobLimits(const PackingJobConfig& config, const SubmissionLimits& limits);

/// Parse a submitted job body, refuse explicit-body jobs, check the limits.
[[nodiscard]] Submission checkSubmission(std::string_view body, const SubmissionLimits& limits);

}  // namespace cubepack
