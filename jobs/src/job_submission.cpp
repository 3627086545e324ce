#include "cubepack/jobs/job_submission.hpp"

#include <cstdio>
#include <stdexcept>

namespace cubepack {

namespace {

std::string seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%g s", s);
  return text;
}

}  // namespace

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
  PackingJob job;
  try {
    job = toPackingJob(parse.config);  // as `cubepack validate`: the vibration's two given of A, f, gamma
  } catch (const std::invalid_argument& e) {
    out.errors.push_back({"vibration", e.what()});
    return out;
  }
  const PackingConfig& p = parse.config.packing;
  if (p.count > limits.max_particles)
    out.errors.push_back({"particle.count", std::to_string(p.count) + " particles are more than this server's limit of " +
                                                std::to_string(limits.max_particles) + " (--max-particles)"});
  const double vibration = job.vibration.cycles / job.vibration.frequency;
  const double pour = p.pour.settle.max_time, relax = p.relax.max_time;
  const double total = pour + vibration + relax;
  if (!(total <= limits.max_simulated_time)) {
    // Name the part that contributes most, so the fix is obvious.
    const char* field = vibration >= pour && vibration >= relax ? "vibration.cycles"
                        : pour >= relax                         ? "pour.max_time"
                                                                : "relax.max_time";
    out.errors.push_back({field, "the protocol may run " + seconds(total) +
                                     " of simulated time (pour.max_time + vibration + relax.max_time), more than "
                                     "this server's limit of " +
                                     seconds(limits.max_simulated_time) + " (--max-simulated-time)"});
  }
  out.document = toJson(parse.config);
  out.config = std::move(parse.config);
  return out;
}

}  // namespace cubepack
