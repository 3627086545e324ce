#pragma once
// The answer of POST /api/jobs/estimate: what a job will cost (job_cost.hpp), the wall time that takes at this
// server's measured throughput, and each of the server's limits with the job's value of it, so that a form can
// say before submitting whether the server would take the job, and which field to change when not.
#include <map>
#include <mutex>
#include <string>

#include <nlohmann/json.hpp>

#include "cubepack/jobs/job_submission.hpp"

namespace cubepack::server {

/// Surface-sphere steps per second of one thread on this server, measured (measureThroughput) at the first
/// estimate of a particle shape and kept: the rate depends on the shape far more than on the rest of the job.
class ThroughputGauge {
 public:
  /// The rate for `job`'s particle shape (sphere-steps/s); measures it (a fraction of a second) when new.
  [[nodiscard]] double of(const PackingJobConfig& job);

 private:
  std::mutex mutex_;  ///< held while measuring, so that a burst of estimates measures a shape once
  std::map<std::string, double> rates_;  ///< by the shape's JSON
};

/// The estimate of `config` as `assessment` weighed it, with its wall time at `throughput` (sphere-steps/s of
/// one thread; 0 when not measured).
[[nodiscard]] nlohmann::json jobEstimateJson(const JobConfig& config, const JobAssessment& assessment, double throughput);

/// The OpenAPI schema of jobEstimateJson's answer.
[[nodiscard]] nlohmann::json jobEstimateSchema();

}  // namespace cubepack::server
