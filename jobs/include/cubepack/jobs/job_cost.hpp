#pragma once
// What a vibrated-packing job will cost before it runs: its element spheres, memory, time steps and
// sphere-steps (docs/architecture.md, "Limits by cost"). The server refuses jobs beyond its limits on these,
// not only on the particle count, and `cubepack validate` prints them with the wall time they would take at
// this machine's throughput.
#include "cubepack/jobs/job_config.hpp"

namespace cubepack {

struct JobCost {
  long bodies = 0;
  long element_spheres = 0;     ///< every element sphere of every body (-)
  long surface_spheres = 0;     ///< those that can touch anything: the contact search's (-)
  double memory_bytes = 0;      ///< estimated peak memory of the run (bytes)
  double time_step = 0;         ///< as the job will resolve it (s)
  double simulated_time = 0;    ///< expected: the fall, pour.min_time, the vibration and relax.min_time (s)
  double steps = 0;             ///< simulated_time / time_step (-)
  double sphere_steps = 0;      ///< surface spheres x steps: what the run's time is proportional to (-)
};

/// Peak memory per surface sphere of a dense bed (its share of the state, the contact lists and their history,
/// the neighbour grid) and of the process itself (libraries, the renderer), for the memory estimate.
inline constexpr double kBytesPerSurfaceSphere = 600;
inline constexpr double kProcessBytes = 150e6;

/// The cost of `job`; inserts its particles to resolve the automatic time step as the run will.
[[nodiscard]] JobCost estimateCost(const PackingJobConfig& job);

/// Surface-sphere steps per second of one thread on this machine now, timed on a small bed of `job`'s particle
/// shape settling on a floor (a fraction of a second).
[[nodiscard]] double measureThroughput(const PackingJobConfig& job);

}  // namespace cubepack
