#include "cubepack/jobs/job_submission.hpp"

#include <cstdio>

namespace cubepack {

namespace {

std::string seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%g s", s);
  return text;
}

}  // namespace

std::vector<ConfigError> checkJobLimits(const PackingJobConfig& config, const SubmissionLimits& limits) {
  std::vector<ConfigError> errors;
  const PackingJob& p = config.job;
  if (p.count > limits.max_particles)
    errors.push_back({"particle.count", std::to_string(p.count) + " particles are more than this server's limit of " +
                                            std::to_string(limits.max_particles) + " (--max-particles)"});
  const double vibration = p.vibration.duration();
  const double pour = p.pour.settle.max_time, relax = p.relax.max_time;
  const double total = pour + vibration + relax;
  if (!(total <= limits.max_simulated_time)) {
    // Name the part that contributes most, so the fix is obvious.
    const char* field = vibration >= pour && vibration >= relax ? "vibration.cycles"
                        : pour >= relax                         ? "pour.max_time"
                                                                : "relax.max_time";
    errors.push_back({field, "the protocol may run " + seconds(total) +
                                 " of simulated time (pour.max_time + vibration + relax.max_time), more than "
                                 "this server's limit of " +
                                 seconds(limits.max_simulated_time) + " (--max-simulated-time)"});
  }
  return errors;
}

Submission checkSubmission(std::string_view body, const SubmissionLimits& limits) {
  Submission out;
  JobParse parse = parseJobConfigText(body);
  if (!parse.ok()) {
    out.errors = std::move(parse.errors);
    return out;
  }
  if (!parse.config.isPackingJob()) {
    out.errors.push_back({"bodies", "the server runs vibrated-packing jobs only; run explicit-body jobs with cubepack run"});
    return out;
  }
  out.errors = checkJobLimits(parse.config.packing(), limits);
  out.document = toJson(parse.config);
  out.config = std::move(parse.config);
  return out;
}

}  // namespace cubepack
