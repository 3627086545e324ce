#pragma once
// Neighbour search over element spheres on a uniform cell grid: cost linear in the number of spheres.
#include <vector>

#include "cubepack/types.hpp"

namespace cubepack {

/// Candidate pairs in compressed-row form: the partners of sphere i are
/// partner[row_start[i]] .. partner[row_start[i+1]-1], each j > i, in ascending order.
struct PairList {
  std::vector<int> row_start;
  std::vector<int> partner;
  std::size_t size() const { return partner.size(); }
};

/// All pairs i < j of spheres of different owners with |x_i - x_j| < r_i + r_j + skin.
/// The result is the same for any thread count.
void buildPairList(const std::vector<Vec3>& position, const std::vector<double>& radius,
                   const std::vector<int>& owner, double skin, int threads, PairList& out);

}  // namespace cubepack
