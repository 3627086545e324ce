#pragma once
// Radial distribution function g(r) of body centres in the sampling region (docs/physics.md §6), normalised by the
// ideal-gas count in each shell.
#include <vector>

#include "cubepack/analysis/sampling_region.hpp"
#include "cubepack/snapshot.hpp"

namespace cubepack::analysis {

struct RdfSettings {
  double r_max = 3;         ///< largest distance, in units of the length a (-)
  double bin_width = 0.05;  ///< shell width (a)
};

struct RadialDistribution {
  std::vector<double> r;        ///< shell mid radii (m)
  std::vector<double> g;        ///< g(r) (-); NaN in every shell when there is no reference body
  std::vector<double> g_error;  ///< pair-count error of each shell (-); excludes the fluctuation common to all shells
                                ///< from the density about the references (~1/sqrt(reference_bodies) relative)
  std::vector<long> counts;     ///< reference-neighbour pairs in each shell (-)
  double bin_width = 0;         ///< (m)
  int region_bodies = 0;        ///< centres in the region (-)
  int reference_bodies = 0;     ///< centres in the region shrunk by r_max - its bed_margin: the references (-)
  double number_density = 0;    ///< (region_bodies - 1) / region volume (1/m^3)
};

/// Neighbours are all other centres (periodic images included). References are the centres at least
/// r_max - region.bed_margin inside the region, bed_margin being how far the bed reaches beyond the region on
/// every face (samplingRegion sets it to the region's insets; 0 for a region made by hand): every shell about a
/// reference then lies in the bed, whether or not in the region. Without it a region a few a tall, as a bed of ten
/// layers has, would hold no reference. g = counts / (references x number density of the region x shell
/// volume), which for uniformly placed centres has expectation 1 in every shell.
[[nodiscard]] RadialDistribution radialDistribution(const Snapshot& snapshot, const SamplingRegion& region, double a,
                                                    const RdfSettings& settings = {}, int threads = 0);

}  // namespace cubepack::analysis
