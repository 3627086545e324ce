#pragma once
// Packing density (docs/physics.md §6): the solid fraction of the sampling region by point sampling against three
// volumes of each particle (the true solid, the convex hull of its element spheres, their union); and the
// whole-bed density.
#include <cstdint>

#include "cubepack/analysis/sampling_region.hpp"
#include "cubepack/snapshot.hpp"

namespace cubepack::analysis {

struct DensitySettings {
  long samples = 1000000;   ///< independent uniform sample points in the region (-)
  std::uint64_t seed = 1;   ///< seed of the sample points (-); the same seed gives the same points
};

struct PackingDensity {
  double solid = 0;            ///< fraction of points inside a true solid (cube of edge a): the headline (-)
  double solid_error = 0;      ///< its standard error sqrt(p(1-p)/n) (-)
  double hull = 0;             ///< fraction inside the convex hull of some body's element spheres (-); NaN if not computed
  double hull_error = 0;       ///< (-)
  double sphere_union = 0;     ///< fraction of points inside an element sphere of some body (-)
  double sphere_union_error = 0;  ///< (-)
  long samples = 0;            ///< n, the points drawn (-)
  double region_volume = 0;    ///< (m^3)
};

/// Point-sampled solid fraction of `region`; NaN fractions and zero errors when the region is empty.
[[nodiscard]] PackingDensity packingDensity(const Snapshot& snapshot, const SamplingRegion& region,
                                            const DensitySettings& settings = {}, int threads = 0);

/// Total true-solid volume of all bodies over (container section area x bed height) (-); bed height in m.
[[nodiscard]] double wholeBedDensity(const Snapshot& snapshot, double bed_height);

}  // namespace cubepack::analysis
