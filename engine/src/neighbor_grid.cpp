#include "cubepack/neighbor_grid.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace cubepack {

void buildPairList(const std::vector<Vec3>& position, const std::vector<double>& radius,
                   const std::vector<int>& owner, double skin, int threads, PairList& out) {
  const int n = static_cast<int>(position.size());
  out.row_start.assign(n + 1, 0);
  out.partner.clear();
  if (n == 0) return;

  Vec3 lo = position[0], hi = position[0];
  double r_max = 0;
  for (int i = 0; i < n; ++i) {
    lo = lo.cwiseMin(position[i]);
    hi = hi.cwiseMax(position[i]);
    r_max = std::max(r_max, radius[i]);
  }
  // Cells at least as wide as the longest pair distance, so partners lie in the 27 cells around a sphere.
  // A sparse cloud (one far-flung sphere) would ask for a huge grid: widen the cells until the grid has
  // no more cells than a few per sphere, which keeps memory and the cell sweep linear in n.
  double cell = std::max(2 * r_max + skin, 1e-12);
  const Vec3 extent = hi - lo;
  std::int64_t dims[3];
  for (;;) {
    for (int k = 0; k < 3; ++k) dims[k] = static_cast<std::int64_t>(extent[k] / cell) + 1;
    if (dims[0] * dims[1] * dims[2] <= 4 * std::int64_t(n) + 64) break;
    cell *= 1.5;
  }
  const std::int64_t cell_count = dims[0] * dims[1] * dims[2];
  auto cellCoord = [&](const Vec3& p, int k) {
    return std::min<std::int64_t>(dims[k] - 1, static_cast<std::int64_t>((p[k] - lo[k]) / cell));
  };

  // Counting sort of spheres by cell, in index order within a cell.
  std::vector<std::int64_t> cell_of(n);
  std::vector<int> cell_start(cell_count + 1, 0);
  for (int i = 0; i < n; ++i) {
    const Vec3& p = position[i];
    cell_of[i] = (cellCoord(p, 2) * dims[1] + cellCoord(p, 1)) * dims[0] + cellCoord(p, 0);
    ++cell_start[cell_of[i] + 1];
  }
  for (std::int64_t c = 0; c < cell_count; ++c) cell_start[c + 1] += cell_start[c];
  std::vector<int> sorted(n);
  {
    std::vector<int> fill(cell_start.begin(), cell_start.end() - 1);
    for (int i = 0; i < n; ++i) sorted[fill[cell_of[i]]++] = i;
  }

  // Each thread takes a contiguous block of rows; the blocks are joined in row order, so the list is the
  // same for any thread count.
  const int nt = std::max(1, threads > 0 ? threads : omp_get_max_threads());
  std::vector<std::vector<int>> block_partners(nt);
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    const int begin = static_cast<int>(std::int64_t(n) * t / nt), end = static_cast<int>(std::int64_t(n) * (t + 1) / nt);
    std::vector<int>& mine = block_partners[t];
    for (int i = begin; i < end; ++i) {
      const std::size_t row_begin = mine.size();
      const Vec3& p = position[i];
      const std::int64_t cx = cellCoord(p, 0), cy = cellCoord(p, 1), cz = cellCoord(p, 2);
      for (std::int64_t z = std::max<std::int64_t>(0, cz - 1); z <= std::min(dims[2] - 1, cz + 1); ++z)
        for (std::int64_t y = std::max<std::int64_t>(0, cy - 1); y <= std::min(dims[1] - 1, cy + 1); ++y)
          for (std::int64_t x = std::max<std::int64_t>(0, cx - 1); x <= std::min(dims[0] - 1, cx + 1); ++x) {
            const std::int64_t c = (z * dims[1] + y) * dims[0] + x;
            for (int s = cell_start[c]; s < cell_start[c + 1]; ++s) {
              const int j = sorted[s];
              if (j <= i || owner[j] == owner[i]) continue;
              const double reach = radius[i] + radius[j] + skin;
              if ((position[j] - p).squaredNorm() < reach * reach) mine.push_back(j);
            }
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
