#include "cubepack/jobs/job_cost.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace cubepack {

JobCost estimateCost(const PackingJobConfig& config) {
  const PackingJob& job = config.job;
  const VibratedPacking packing(job);
  const ShapeTemplate& shape = packing.particle();
  JobCost cost;
  cost.bodies = job.count;
  cost.element_spheres = static_cast<long>(shape.radii.size()) * job.count;
  cost.surface_spheres = static_cast<long>(shape.surfaceCount()) * job.count;
  cost.memory_bytes = kProcessBytes + kBytesPerSurfaceSphere * static_cast<double>(cost.surface_spheres);
  cost.time_step = packing.job().simulation.time_step;
  // The bed falls from the top of the insertion region (each batch its own fall, one after the other), then
  // settles for at least pour.min_time.
  double top = 0;
  for (const Vec3& x : packing.snapshot().position) top = std::max(top, x.z() - job.container.floor_z);
  const double g = job.simulation.gravity.norm();
  double fall = g > 0 ? std::sqrt(2 * top / g) : 0;
  if (job.pour.method == PourMethod::Batches && g > 0)
    fall = packing.batchCount() * freeFallTime(job.pour, g, batchFallHeight(job.pour) * packing.particleSize());
  cost.simulated_time = fall + job.pour.settle.min_time + job.vibration.duration() + job.relax.min_time;
  cost.steps = cost.simulated_time / cost.time_step;
  cost.sphere_steps = cost.steps * static_cast<double>(cost.surface_spheres);
  return cost;
}

double measureThroughput(const PackingJobConfig& config) {
  PackingJob job = config.job;
  job.count = 100;
  const double a = job.particle.type == ShapeSpec::Type::Sphere ? 2 * job.particle.radius : job.particle.sides.maxCoeff();
  job.container = ContainerSpec{};
  job.container.width = job.container.depth = 6 * a;
  job.simulation.threads = 1;
  job.pour.drop_speed = 0;
  VibratedPacking packing(job);
  const long spheres = static_cast<long>(packing.particle().surfaceCount()) * job.count;
  // Past the first steps (caches, lists), time steps until a quarter of a second has gone.
  for (int i = 0; i < 20; ++i) (void)packing.advance();
  const auto start = std::chrono::steady_clock::now();
  const long first = packing.simulation().stepCount();
  double elapsed = 0;
  while (elapsed < 0.25 && !packing.done()) {
    (void)packing.advance();
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  const long steps = packing.simulation().stepCount() - first;
  return elapsed > 0 ? static_cast<double>(steps) * static_cast<double>(spheres) / elapsed : 0;
}

}  // namespace cubepack
