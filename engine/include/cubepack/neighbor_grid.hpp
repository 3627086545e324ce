#pragma once
// Neighbour search over element spheres on a uniform cell grid: cost linear in the number of spheres.
#include <cmath>
#include <vector>

#include "cubepack/types.hpp"

namespace cubepack {

/// Periodic boundaries: along each flagged axis, space repeats with period `length` from `lo`.
struct Periodicity {
  bool periodic[3] = {false, false, false};
  Vec3 lo = Vec3::Zero();
  Vec3 length = Vec3::Ones();  ///< (m)

  bool any() const { return periodic[0] || periodic[1] || periodic[2]; }
  /// The shortest image of a separation vector.
  Vec3 minimumImage(Vec3 d) const {
    for (int k = 0; k < 3; ++k)
      if (periodic[k]) d[k] -= length[k] * std::nearbyint(d[k] / length[k]);
    return d;
  }
};

/// Candidate pairs in compressed-row form: the partners of sphere i are
/// partner[row_start[i]] .. partner[row_start[i+1]-1], each j > i, in ascending order.
struct PairList {
  std::vector<int> row_start;
  std::vector<int> partner;
  std::size_t size() const { return partner.size(); }
};

/// All pairs i < j of spheres of different owners with |x_i - x_j| < r_i + r_j + skin (the shortest image
/// across periodic boundaries). The result is the same for any thread count. Along a periodic axis the
/// period must be at least twice the longest pair distance.
void buildPairList(const std::vector<Vec3>& position, const std::vector<double>& radius,
                   const std::vector<int>& owner, double skin, int threads, PairList& out,
                   const Periodicity& periodicity = {});

}  // namespace cubepack
