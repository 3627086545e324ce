#pragma once
// Coordination number (docs/physics.md §6): per body, the number of distinct other bodies it touches through at least
// one element contact; walls are counted apart.
#include <vector>

#include "cubepack/analysis/sampling_region.hpp"
#include "cubepack/snapshot.hpp"

namespace cubepack::analysis {

struct Coordination {
  std::vector<int> per_body;        ///< distinct other bodies each body touches (-)
  std::vector<int> wall_contacts;   ///< distinct walls each body touches (-)
  std::vector<long> histogram;      ///< histogram[k]: bodies with coordination number k, k = 0 .. max (-)
  double mean = 0;                  ///< mean over all bodies (-)
  double mean_in_region = 0;        ///< mean over bodies whose centre lies in the region: the headline (-); NaN if none
  int bodies_in_region = 0;         ///< (-)
  int bodies_touching_walls = 0;    ///< bodies with at least one wall contact (-)
  long touching_pairs = 0;          ///< distinct body pairs in contact (-)
};

[[nodiscard]] Coordination coordination(const Snapshot& snapshot, const SamplingRegion& region);

}  // namespace cubepack::analysis
