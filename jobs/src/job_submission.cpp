#include "cubepack/jobs/job_submission.hpp"

#include <cmath>
#include <cstdio>

#include "cubepack/jobs/job_cost.hpp"

namespace cubepack {

namespace {

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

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
  if (!errors.empty()) return errors;
  // The cost: element spheres first (a count), then what needs the particles inserted (memory, steps).
  const ShapeSpec& particle = p.particle;
  const bool box = particle.type == ShapeSpec::Type::Cube || particle.type == ShapeSpec::Type::Cuboid;
  const char* shape_field = box ? "particle.spheres_per_edge" : "particle.count";
  const double per_body = box ? std::pow(particle.spheres_per_edge, 3) : 1;  // at most n^3 for a lattice
  if (per_body * p.count > static_cast<double>(limits.max_element_spheres)) {
    errors.push_back({shape_field, number(per_body * p.count) + " element spheres (" + std::to_string(p.count) +
                                       " particles) are more than this server's limit of " +
                                       number(static_cast<double>(limits.max_element_spheres)) +
                                       " (--max-element-spheres)"});
    return errors;
  }
  const JobCost cost = estimateCost(config);
  if (cost.memory_bytes > limits.max_memory_bytes)
    errors.push_back({"particle.count", "the job needs about " + number(cost.memory_bytes / 1e9) +
                                            " GB of memory, more than this server's limit of " +
                                            number(limits.max_memory_bytes / 1e9) + " GB (--max-memory)"});
  if (cost.sphere_steps > limits.max_sphere_steps)
    errors.push_back({"vibration.cycles", "the job costs about " + number(cost.sphere_steps) + " sphere-steps (" +
                                              number(static_cast<double>(cost.surface_spheres)) + " spheres x " +
                                              number(cost.steps) + " steps of " + number(cost.time_step) +
                                              " s), more than this server's limit of " + number(limits.max_sphere_steps) +
                                              " (--max-sphere-steps)"});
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
