#pragma once
// Neighbour search over element spheres on a uniform cell grid: cost linear in the number of spheres.
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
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

/// The spheres binned in cells, as buildPairList leaves them. A caller that builds lists again and again keeps
/// one and passes it back, so that a build reuses these arrays instead of allocating them and touching fresh
/// memory (about a third of a build's time on a bed of 100 000 spheres). What it held never changes a list.
struct NeighborGrid {
  std::int64_t dims[3] = {1, 1, 1};  ///< cells along x, y, z
  bool periodic[3] = {false, false, false};
  bool dense = true;  ///< an array of all cells; else only the occupied ones, sorted by (z, y, x)
  std::vector<int> cell_start;  ///< the spheres of cell (slot) q: sorted[cell_start[q]] .. sorted[cell_start[q+1]-1]
  std::vector<std::array<std::int64_t, 3>> occupied;  ///< sparse: the (z, y, x) of each slot
  std::vector<int> sorted;  ///< sphere indices in cell order, in index order within a cell
  // The spheres' positions, radii and owners in cell order, so that the search reads each cell's spheres from
  // one contiguous stretch.
  std::vector<Vec3> pos;
  std::vector<double> radius;
  std::vector<int> owner;
  std::vector<int> run_end;  ///< the first place after each in cell order that holds another owner's sphere
  // Working arrays of the binning and the search.
  std::vector<std::int64_t> cell_of;
  std::vector<int> fill;
  std::vector<std::vector<std::array<int, 2>>> found;  ///< per thread, the pairs (i < j) it found
};

/// All pairs i < j of spheres of different owners with |x_i - x_j| < r_i + r_j + skin (the shortest image
/// across periodic boundaries). The result is the same for any thread count. Along a periodic axis the
/// period must be at least twice the longest pair distance. `grid`: one kept from an earlier build, or none.
void buildPairList(const std::vector<Vec3>& position, const std::vector<double>& radius,
                   const std::vector<int>& owner, double skin, int threads, PairList& out,
                   const Periodicity& periodicity = {}, NeighborGrid* grid = nullptr);

/// Runs job(member) for member = 0 .. members - 1, at once on threads of the caller's choosing, and returns
/// when all are done.
using ParallelRun = std::function<void(int members, const std::function<void(int member)>& job)>;

/// The same list, the search shared among `members` (or done by one where the spheres are few) and run by
/// `run`: a caller with threads of its own (the time step's team) runs it on them rather than on OpenMP's.
void buildPairList(const std::vector<Vec3>& position, const std::vector<double>& radius,
                   const std::vector<int>& owner, double skin, int members, const ParallelRun& run, PairList& out,
                   const Periodicity& periodicity, NeighborGrid* grid);

}  // namespace cubepack
