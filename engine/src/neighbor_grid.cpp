#include "cubepack/neighbor_grid.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace cubepack {

void buildPairList(const std::vector<Vec3>& position, const std::vector<double>& radius,
                   const std::vector<int>& owner, double skin, int threads, PairList& out,
                   const Periodicity& periodicity) {
  const int n = static_cast<int>(position.size());
  out.row_start.assign(n + 1, 0);
  out.partner.clear();
  if (n == 0) return;

  // Along periodic axes positions are binned wrapped into the period.
  auto wrapped = [&](const Vec3& p) {
    Vec3 w = p;
    for (int k = 0; k < 3; ++k)
      if (periodicity.periodic[k]) {
        w[k] = periodicity.lo[k] + std::fmod(p[k] - periodicity.lo[k], periodicity.length[k]);
        if (w[k] < periodicity.lo[k]) w[k] += periodicity.length[k];
      }
    return w;
  };
  std::vector<Vec3> binned(n);
  for (int i = 0; i < n; ++i) binned[i] = wrapped(position[i]);
  Vec3 lo = binned[0], hi = binned[0];
  double r_max = 0;
  for (int i = 0; i < n; ++i) {
    lo = lo.cwiseMin(binned[i]);
    hi = hi.cwiseMax(binned[i]);
    r_max = std::max(r_max, radius[i]);
  }
  for (int k = 0; k < 3; ++k)
    if (periodicity.periodic[k]) {
      lo[k] = periodicity.lo[k];
      hi[k] = periodicity.lo[k] + periodicity.length[k];
    }
  // Cells at least as wide as the longest pair distance, so partners lie in the 27 cells around a sphere;
  // along a periodic axis the cells tile the period exactly. A compact cloud is binned in a dense array of
  // cells; a sparse one (a few far-flung spheres) would need a huge array, so its occupied cells are sorted
  // instead and found by binary search.
  const double cell = std::max(2 * r_max + skin, 1e-12);
  const Vec3 extent = hi - lo;
  std::int64_t dims[3];
  Vec3 width;
  double cells_needed = 1;
  for (int k = 0; k < 3; ++k) {
    const double count = periodicity.periodic[k] ? std::max(1.0, std::floor(extent[k] / cell)) : std::floor(extent[k] / cell) + 1;
    cells_needed *= count;
    dims[k] = static_cast<std::int64_t>(std::min(count, 4e18));
    width[k] = periodicity.periodic[k] ? extent[k] / dims[k] : cell;
  }
  const bool dense = cells_needed <= 4.0 * n + 64;
  auto cellCoord = [&](const Vec3& p, int k) {
    const double c = std::clamp(std::floor((p[k] - lo[k]) / width[k]), 0.0, double(dims[k] - 1));
    return static_cast<std::int64_t>(c);
  };
  using CellKey = std::array<std::int64_t, 3>;  // (z, y, x): sorts like the dense array's index
  auto keyOf = [&](const Vec3& p) { return CellKey{cellCoord(p, 2), cellCoord(p, 1), cellCoord(p, 0)}; };

  // Spheres grouped by cell, in index order within a cell; `cellSpan(key)` gives the group of a cell.
  std::vector<int> sorted(n);
  std::vector<int> cell_start;
  std::vector<CellKey> occupied;  // sparse mode: the occupied cells in key order
  if (dense) {
    const std::int64_t cell_count = dims[0] * dims[1] * dims[2];
    std::vector<std::int64_t> cell_of(n);
    cell_start.assign(cell_count + 1, 0);
    for (int i = 0; i < n; ++i) {
      const CellKey key = keyOf(binned[i]);
      cell_of[i] = (key[0] * dims[1] + key[1]) * dims[0] + key[2];
      ++cell_start[cell_of[i] + 1];
    }
    for (std::int64_t c = 0; c < cell_count; ++c) cell_start[c + 1] += cell_start[c];
    std::vector<int> fill(cell_start.begin(), cell_start.end() - 1);
    for (int i = 0; i < n; ++i) sorted[fill[cell_of[i]]++] = i;
  } else {
    std::vector<std::pair<CellKey, int>> keyed(n);
    for (int i = 0; i < n; ++i) keyed[i] = {keyOf(binned[i]), i};
    std::sort(keyed.begin(), keyed.end());
    for (int i = 0; i < n; ++i) {
      sorted[i] = keyed[i].second;
      if (i == 0 || keyed[i].first != keyed[i - 1].first) {
        occupied.push_back(keyed[i].first);
        cell_start.push_back(i);
      }
    }
    cell_start.push_back(n);
  }
  auto cellSpan = [&](const CellKey& key) -> std::pair<int, int> {
    if (dense) {
      const std::int64_t c = (key[0] * dims[1] + key[1]) * dims[0] + key[2];
      return {cell_start[c], cell_start[c + 1]};
    }
    const auto it = std::lower_bound(occupied.begin(), occupied.end(), key);
    if (it == occupied.end() || *it != key) return {0, 0};
    const std::size_t c = it - occupied.begin();
    return {cell_start[c], cell_start[c + 1]};
  };

  // The spheres' positions, radii and owners in cell order, so that the search reads each cell's spheres from
  // one contiguous stretch; and along x the (up to) three neighbouring cells of a row of the dense array are
  // one stretch too.
  std::vector<Vec3> cell_pos(n);
  std::vector<double> cell_radius(n);
  std::vector<int> cell_owner(n);
  for (int s = 0; s < n; ++s) {
    cell_pos[s] = position[sorted[s]];
    cell_radius[s] = radius[sorted[s]];
    cell_owner[s] = owner[sorted[s]];
  }

  // Each thread takes a contiguous block of rows; the blocks are joined in row order, so the list is the
  // same for any thread count.
  // Small lists are built on one thread: starting threads would cost more than the work.
  const int nt = n < 4096 ? 1 : std::max(1, threads > 0 ? threads : omp_get_max_threads());
  std::vector<std::vector<int>> block_partners(nt);
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    const int begin = static_cast<int>(std::int64_t(n) * t / nt), end = static_cast<int>(std::int64_t(n) * (t + 1) / nt);
    std::vector<int>& mine = block_partners[t];
    std::vector<std::int64_t> range[3];
    std::vector<std::pair<int, int>> spans;
    for (int i = begin; i < end; ++i) {
      const std::size_t row_begin = mine.size();
      const Vec3& p = binned[i];
      // The (up to) 27 cells around sphere i, wrapped along periodic axes, each once.
      for (int k = 0; k < 3; ++k) {
        range[k].clear();
        const std::int64_t c = cellCoord(p, k);
        for (std::int64_t d = -1; d <= 1; ++d) {
          std::int64_t m = c + d;
          if (periodicity.periodic[k])
            m = (m + dims[k]) % dims[k];
          else if (m < 0 || m >= dims[k])
            continue;
          if (std::find(range[k].begin(), range[k].end(), m) == range[k].end()) range[k].push_back(m);
        }
      }
      // Consecutive x cells of a dense row are one span of the cell order.
      const bool x_consecutive = dense && range[0].back() - range[0].front() == std::int64_t(range[0].size()) - 1;
      spans.clear();
      for (std::int64_t z : range[2])
        for (std::int64_t y : range[1]) {
          if (x_consecutive) {
            spans.push_back({cellSpan(CellKey{z, y, range[0].front()}).first, cellSpan(CellKey{z, y, range[0].back()}).second});
            continue;
          }
          for (std::int64_t x : range[0]) spans.push_back(cellSpan(CellKey{z, y, x}));
        }
      const Vec3 pos_i = position[i];
      const double radius_i = radius[i];
      const int owner_i = owner[i];
      for (const auto& [first, last] : spans)
        for (int s = first; s < last; ++s) {
          const int j = sorted[s];
          if (j <= i || cell_owner[s] == owner_i) continue;
          const double reach = radius_i + cell_radius[s] + skin;
          if (periodicity.minimumImage(cell_pos[s] - pos_i).squaredNorm() < reach * reach) mine.push_back(j);
        }
      std::sort(mine.begin() + row_begin, mine.end());
      out.row_start[i + 1] = static_cast<int>(mine.size() - row_begin);
    }
  }
  for (int i = 0; i < n; ++i) out.row_start[i + 1] += out.row_start[i];
  out.partner.reserve(out.row_start[n]);
  for (const auto& block : block_partners) out.partner.insert(out.partner.end(), block.begin(), block.end());
}

}  // namespace cubepack
