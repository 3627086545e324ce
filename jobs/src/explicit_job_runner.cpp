#include "cubepack/jobs/explicit_job_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

#include "cubepack/io/trajectory_writer.hpp"
#include "cubepack/jobs/result_files.hpp"

namespace cubepack {

namespace {

std::string bodyField(int i) { return "bodies[" + std::to_string(i) + "]"; }

/// "3.2" for 0.032: a fraction as a percentage with three significant digits.
std::string percent(double fraction) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", 100 * fraction);
  return text;
}

}  // namespace

double expectedMaxSpeed(const ExplicitJobConfig& config, const std::vector<double>& bounding_radius) {
  const auto& bodies = config.bodies;
  double body_speed = 0;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    body_speed = std::max(body_speed, bodies[i].velocity.norm() + bodies[i].angular_velocity.norm() * bounding_radius[i]);
  }
  // Speed gained in free fall, v = sqrt(2 g h), over the largest drop any body can make.
  double fall = 0;
  const Vec3& gravity = config.simulation.gravity;
  const double g = gravity.norm();
  if (g > 0 && !bodies.empty()) {
    const Vec3 up = -gravity / g;
    double lowest = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < bodies.size(); ++i) lowest = std::min(lowest, bodies[i].position.dot(up) - bounding_radius[i]);
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const double bottom = bodies[i].position.dot(up) - bounding_radius[i];
      double drop = bottom - lowest;
      // Height above the nearest upward-facing wall below the body, measured along gravity.
      double to_wall = std::numeric_limits<double>::infinity();
      for (const auto& w : config.walls) {
        const double cosine = w.normal.dot(up);
        const double distance = (bodies[i].position - w.point).dot(w.normal) - bounding_radius[i];
        if (cosine > 1e-6 && distance >= 0) to_wall = std::min(to_wall, distance / cosine);
      }
      if (std::isfinite(to_wall)) drop = std::max(drop, to_wall);
      fall = std::max(fall, drop);
    }
  }
  double wall_speed = 0;
  for (const auto& w : config.walls) wall_speed = std::max(wall_speed, w.motion.amplitude * 2 * kPi * w.motion.frequency);
  return std::max(0.1, body_speed + std::sqrt(2 * g * fall) + wall_speed);
}

JobPreparation prepareExplicitJob(const JobConfig& job) {
  JobPreparation result;
  result.errors = validateJobConfig(job);
  if (!result.errors.empty()) return result;
  const ExplicitJobConfig& config = job.explicitBodies();
  const SimulationSettings& settings = config.simulation;

  // One template per distinct shape: equal specs have equal JSON, which keys the cache.
  std::map<std::string, int> template_of;
  std::vector<ShapeTemplate> templates;
  std::vector<int> body_template;
  std::vector<double> bounding_radius;
  for (int i = 0; i < static_cast<int>(config.bodies.size()); ++i) {
    const auto& spec = config.bodies[i].shape;
    const auto key = toJson(spec).dump();
    auto it = template_of.find(key);
    if (it == template_of.end()) {
      try {
        templates.push_back(makeTemplate(spec, settings.material.density, config.mass_model));
      } catch (const std::invalid_argument& e) {
        result.errors.push_back({bodyField(i) + ".shape", e.what()});
        return result;
      }
      it = template_of.emplace(key, static_cast<int>(templates.size()) - 1).first;
    }
    body_template.push_back(it->second);
    bounding_radius.push_back(templates[it->second].bounding_radius);
  }

  JobConfig filled = job;
  SimulationSettings& filled_settings = filled.simulation();
  const double max_speed = expectedMaxSpeed(config, bounding_radius);
  if (!(filled_settings.time_step > 0))
    filled_settings.time_step = autoTimeStep(templates, settings.material, settings.wall_material, max_speed);

  std::optional<Simulation> simulation;
  try {
    simulation.emplace(filled_settings);
    for (const auto& t : templates) simulation->addShape(t);
    for (std::size_t i = 0; i < config.bodies.size(); ++i) {
      const auto& b = config.bodies[i];
      simulation->addBody({body_template[i], b.position, b.orientation, b.velocity, b.angular_velocity});
    }
    for (const auto& w : config.walls) simulation->addWall(w);
  } catch (const std::invalid_argument& e) {
    result.errors.push_back({"", e.what()});
    return result;
  }

  const auto overlap = simulation->largestOverlap();
  if (overlap.fraction > config.initial_overlap_tolerance) {
    const std::string other = overlap.body_j >= 0 ? bodyField(overlap.body_j)
                                                  : "walls[" + std::to_string(-1 - overlap.body_j) + "]";
    result.errors.push_back({bodyField(overlap.body_i), "overlaps " + other + " by " + percent(overlap.fraction) +
                                                            "% of the element radius at the start (tolerance " +
                                                            percent(config.initial_overlap_tolerance) + "%)"});
    return result;
  }

  // The last step ends at or just past the duration; the small allowance keeps 0.01 / 1e-5 at 1000 steps.
  const double ratio = *config.duration / filled_settings.time_step;
  const long steps = std::max(1L, static_cast<long>(std::ceil(ratio * (1 - 1e-12))));
  result.job.emplace(PreparedJob{std::move(filled), std::move(*simulation), steps, max_speed});
  return result;
}

RunSummary runExplicitJob(PreparedJob& job, const std::filesystem::path& out_dir, const StepProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  std::filesystem::create_directories(out_dir);
  {
    const auto path = out_dir / result_file::kJob;
    std::ofstream out(path);
    out << toJsonText(job.config);
    if (!out) throw std::runtime_error("cannot write " + path.string());
  }
  TrajectoryWriter trajectory(out_dir / result_file::kTrajectory);
  auto& simulation = job.simulation;
  const long every = job.config.explicitBodies().record.every_steps;
  simulation.evaluateForces();  // so that fc of the step-0 record is the contact force at the start
  trajectory.write(simulation);
  for (long n = 1; n <= job.steps; ++n) {
    simulation.step();
    if (n % every == 0 || n == job.steps) trajectory.write(simulation);
    if (progress) progress(n, simulation.time());
  }
  trajectory.close();
  RunSummary summary;
  summary.steps = job.steps;
  summary.records = trajectory.records();
  summary.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace cubepack
