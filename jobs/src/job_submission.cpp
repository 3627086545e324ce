#include "cubepack/jobs/job_submission.hpp"

#include <cmath>
#include <cstdio>

namespace cubepack {

namespace {

std::string shortNumber(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

std::string seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%g s", s);
  return text;
}

/// A check of `value` against `limit`, refused with `field` and the message `why()` makes when over it.
template <class Why>
LimitCheck weigh(const char* quantity, const char* flag, double value, double limit, const char* field, Why why) {
  LimitCheck check{quantity, flag, value, limit, std::nullopt};
  if (!(value <= limit)) check.refusal = ConfigError{field, why()};
  return check;
}

}  // namespace

std::vector<ConfigError> JobAssessment::refusals() const {
  std::vector<ConfigError> out;
  for (const LimitCheck& check : checks)
    if (check.refusal) out.push_back(*check.refusal);
  return out;
}

JobAssessment assessJob(const PackingJobConfig& config, const SubmissionLimits& limits) {
  JobAssessment out;
  const PackingJob& p = config.job;
  out.checks.push_back(weigh("particles", "--max-particles", p.count, limits.max_particles, "particle.count", [&] {
    return std::to_string(p.count) + " particles are more than this server's limit of " +
           std::to_string(limits.max_particles) + " (--max-particles)";
  }));
  const double vibration = p.vibration.duration();
  const double pour = p.pour.settle.max_time, relax = p.relax.max_time;
  const double total = pour + vibration + relax;
  // Name the part that contributes most, so the fix is obvious.
  const char* longest = vibration >= pour && vibration >= relax ? "vibration.cycles"
                        : pour >= relax                         ? "pour.max_time"
                                                                : "relax.max_time";
  out.checks.push_back(weigh("longest_simulated_time", "--max-simulated-time", total, limits.max_simulated_time, longest, [&] {
    return "the protocol may run " + seconds(total) +
           " of simulated time (pour.max_time + vibration + relax.max_time), more than this server's limit of " +
           seconds(limits.max_simulated_time) + " (--max-simulated-time)";
  }));
  // The cost: element spheres first (a count), then what needs the particles inserted (memory, steps).
  const ShapeSpec& particle = p.particle;
  const bool box = particle.type == ShapeSpec::Type::Cube || particle.type == ShapeSpec::Type::Cuboid;
  const double per_body = box ? std::pow(particle.spheres_per_edge, 3) : 1;  // at most n^3 for a lattice
  const double spheres = per_body * p.count;
  out.checks.push_back(weigh("element_spheres", "--max-element-spheres", spheres,
                             static_cast<double>(limits.max_element_spheres),
                             box ? "particle.spheres_per_edge" : "particle.count", [&] {
                               return shortNumber(spheres) + " element spheres (" + std::to_string(p.count) +
                                      " particles) are more than this server's limit of " +
                                      shortNumber(static_cast<double>(limits.max_element_spheres)) +
                                      " (--max-element-spheres)";
                             }));
  if (out.checks[0].refusal || out.checks[2].refusal) return out;
  const JobCost cost = estimateCost(config);
  out.cost = cost;
  out.checks.push_back(weigh("memory_bytes", "--max-memory", cost.memory_bytes, limits.max_memory_bytes, "particle.count", [&] {
    return "the job needs about " + shortNumber(cost.memory_bytes / 1e9) + " GB of memory, more than this server's limit of " +
           shortNumber(limits.max_memory_bytes / 1e9) + " GB (--max-memory)";
  }));
  out.checks.push_back(weigh("sphere_steps", "--max-sphere-steps", cost.sphere_steps, limits.max_sphere_steps,
                             "vibration.cycles", [&] {
                               return "the job costs about " + shortNumber(cost.sphere_steps) + " sphere-steps (" +
                                      shortNumber(static_cast<double>(cost.surface_spheres)) + " spheres x " +
                                      shortNumber(cost.steps) + " steps of " + shortNumber(cost.time_step) +
                                      " s), more than this server's limit of " + shortNumber(limits.max_sphere_steps) +
                                      " (--max-sphere-steps)";
                             }));
  return out;
}

std::vector<ConfigError> checkJobLimits(const PackingJobConfig& config, const SubmissionLimits& limits) {
  return assessJob(config, limits).refusals();
}

Submission parseSubmission(std::string_view body) {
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
  out.document = toJson(parse.config);
  out.config = std::move(parse.config);
  return out;
}

Submission checkSubmission(std::string_view body, const SubmissionLimits& limits) {
  Submission out = parseSubmission(body);
  if (out.ok()) out.errors = checkJobLimits(out.config.packing(), limits);
  return out;
}

}  // namespace cubepack
