#include "cubepack/neighbor_grid.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace cubepack {

namespace {

using CellKey = std::array<std::int64_t, 3>;  // (z, y, x): sorts like the dense array's index

/// The stretches of cell order of a cell's later neighbours, at most one per neighbour cell: a fixed array,
/// since they are worked out for every occupied cell.
struct Spans {
  std::array<std::pair<int, int>, 26> span;
  int count = 0;
  void push_back(std::pair<int, int> s) { span[count++] = s; }
  void clear() { count = 0; }
  const std::pair<int, int>* begin() const { return span.data(); }
  const std::pair<int, int>* end() const { return span.data() + count; }
};

// The cells are numbered in key order ("slots"): every cell of the dense array, or the occupied cells of a
// sparse grid.
std::int64_t slotCount(const NeighborGrid& grid) { return static_cast<std::int64_t>(grid.cell_start.size()) - 1; }

std::int64_t denseIndex(const NeighborGrid& grid, const CellKey& key) {
  return (key[0] * grid.dims[1] + key[1]) * grid.dims[0] + key[2];
}

CellKey keyOfSlot(const NeighborGrid& grid, std::int64_t q) {
  if (!grid.dense) return grid.occupied[q];
  return CellKey{q / (grid.dims[0] * grid.dims[1]), q / grid.dims[0] % grid.dims[1], q % grid.dims[0]};
}

/// A cell of the dense array with all 26 neighbours inside it.
bool isInterior(const NeighborGrid& grid, const CellKey& key) {
  return grid.dense && key[0] >= 1 && key[0] + 1 < grid.dims[2] && key[1] >= 1 && key[1] + 1 < grid.dims[1] &&
         key[2] >= 1 && key[2] + 1 < grid.dims[0];
}

/// The stretch of cell order holding a cell's spheres (empty if it has none).
std::pair<int, int> cellSpan(const NeighborGrid& grid, const CellKey& key) {
  if (grid.dense) {
    const std::int64_t c = denseIndex(grid, key);
    return {grid.cell_start[c], grid.cell_start[c + 1]};
  }
  const auto it = std::lower_bound(grid.occupied.begin(), grid.occupied.end(), key);
  if (it == grid.occupied.end() || *it != key) return {0, 0};
  const std::size_t c = it - grid.occupied.begin();
  return {grid.cell_start[c], grid.cell_start[c + 1]};
}

/// Bins the spheres in cells at least as wide as the longest pair distance, so that partners lie in the 27
/// cells around a sphere. A compact cloud is binned in a dense array of cells; a sparse one (a few far-flung
/// spheres) would need a huge array, so its occupied cells are sorted instead and found by binary search.
void binSpheres(const std::vector<Vec3>& position, const std::vector<double>& radius,
                const std::vector<int>& owner, double skin, const Periodicity& periodicity, NeighborGrid& grid) {
  const int n = static_cast<int>(position.size());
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
  // The bounds along a periodic axis are the period's, so the positions' own bounds are needed (and the
  // positions are the wrapped ones) only along the others.
  Vec3 lo = position[0], hi = position[0];
  double r_max = 0;
  for (int i = 0; i < n; ++i) {
    lo = lo.cwiseMin(position[i]);
    hi = hi.cwiseMax(position[i]);
    r_max = std::max(r_max, radius[i]);
  }
  for (int k = 0; k < 3; ++k)
    if (periodicity.periodic[k]) {
      lo[k] = periodicity.lo[k];
      hi[k] = periodicity.lo[k] + periodicity.length[k];
    }
  // Along a periodic axis the cells tile the period exactly.
  const double cell = std::max(2 * r_max + skin, 1e-12);
  const Vec3 extent = hi - lo;
  Vec3 width;
  double cells_needed = 1;
  for (int k = 0; k < 3; ++k) {
    grid.periodic[k] = periodicity.periodic[k];
    const double count = periodicity.periodic[k] ? std::max(1.0, std::floor(extent[k] / cell)) : std::floor(extent[k] / cell) + 1;
    cells_needed *= count;
    grid.dims[k] = static_cast<std::int64_t>(std::min(count, 4e18));
    width[k] = periodicity.periodic[k] ? extent[k] / grid.dims[k] : cell;
  }
  grid.dense = cells_needed <= 4.0 * n + 64;
  auto cellCoord = [&](const Vec3& p, int k) {
    const double c = std::clamp(std::floor((p[k] - lo[k]) / width[k]), 0.0, double(grid.dims[k] - 1));
    return static_cast<std::int64_t>(c);
  };
  auto keyOf = [&](const Vec3& p) { return CellKey{cellCoord(p, 2), cellCoord(p, 1), cellCoord(p, 0)}; };

  grid.sorted.resize(n);
  grid.cell_start.clear();
  grid.occupied.clear();
  if (grid.dense) {
    const std::int64_t cell_count = grid.dims[0] * grid.dims[1] * grid.dims[2];
    std::vector<std::int64_t>& cell_of = grid.cell_of;
    cell_of.resize(n);
    grid.cell_start.assign(cell_count + 1, 0);
    for (int i = 0; i < n; ++i) {
      cell_of[i] = denseIndex(grid, keyOf(wrapped(position[i])));
      ++grid.cell_start[cell_of[i] + 1];
    }
    for (std::int64_t c = 0; c < cell_count; ++c) grid.cell_start[c + 1] += grid.cell_start[c];
    grid.fill.assign(grid.cell_start.begin(), grid.cell_start.end() - 1);
    for (int i = 0; i < n; ++i) grid.sorted[grid.fill[cell_of[i]]++] = i;
  } else {
    std::vector<std::pair<CellKey, int>> keyed(n);
    for (int i = 0; i < n; ++i) keyed[i] = {keyOf(wrapped(position[i])), i};
    std::sort(keyed.begin(), keyed.end());
    for (int i = 0; i < n; ++i) {
      grid.sorted[i] = keyed[i].second;
      if (i == 0 || keyed[i].first != keyed[i - 1].first) {
        grid.occupied.push_back(keyed[i].first);
        grid.cell_start.push_back(i);
      }
    }
    grid.cell_start.push_back(n);
  }
  grid.pos.resize(n);
  grid.radius.resize(n);
  grid.owner.resize(n);
  for (int s = 0; s < n; ++s) {
    grid.pos[s] = position[grid.sorted[s]];
    grid.radius[s] = radius[grid.sorted[s]];
    grid.owner[s] = owner[grid.sorted[s]];
  }
  grid.run_end.resize(n);
  grid.run_end[n - 1] = n;
  for (int s = n - 2; s >= 0; --s) grid.run_end[s] = grid.owner[s + 1] == grid.owner[s] ? grid.run_end[s + 1] : s + 1;
}

/// The cells around a cell (up to 26, wrapped along periodic axes, each once) that come after it in key
/// order, as stretches of cell order. Neighbourhood is symmetric, so each pair of neighbouring cells is
/// visited once, from the first of the two.
void laterNeighbourSpans(const NeighborGrid& grid, const CellKey& key, Spans& spans) {
  std::array<std::int64_t, 3> range[3];
  int size[3];
  for (int k = 0; k < 3; ++k) {  // range[k] in (x, y, z) order; the key is (z, y, x)
    size[k] = 0;
    const std::int64_t c = key[2 - k];
    for (std::int64_t d = -1; d <= 1; ++d) {
      std::int64_t m = c + d;
      if (grid.periodic[k])
        m = (m + grid.dims[k]) % grid.dims[k];
      else if (m < 0 || m >= grid.dims[k])
        continue;
      if (std::find(range[k].begin(), range[k].begin() + size[k], m) == range[k].begin() + size[k]) range[k][size[k]++] = m;
    }
  }
  spans.clear();
  for (int iz = 0; iz < size[2]; ++iz)
    for (int iy = 0; iy < size[1]; ++iy) {
      const std::int64_t z = range[2][iz], y = range[1][iy];
      if (z < key[0] || (z == key[0] && y < key[1])) continue;  // a whole row before the cell
      const bool same_row = z == key[0] && y == key[1];
      std::int64_t x_lo = INT64_MAX, x_hi = -1;
      int kept = 0;
      for (int ix = 0; ix < size[0]; ++ix)
        if (!same_row || range[0][ix] > key[2]) {
          x_lo = std::min(x_lo, range[0][ix]);
          x_hi = std::max(x_hi, range[0][ix]);
          ++kept;
        }
      if (kept == 0) continue;
      // Consecutive x cells of a dense row are one span of the cell order.
      if (grid.dense && x_hi - x_lo == kept - 1) {
        spans.push_back({cellSpan(grid, CellKey{z, y, x_lo}).first, cellSpan(grid, CellKey{z, y, x_hi}).second});
        continue;
      }
      for (int ix = 0; ix < size[0]; ++ix)
        if (!same_row || range[0][ix] > key[2]) spans.push_back(cellSpan(grid, CellKey{z, y, range[0][ix]}));
    }
}

/// laterNeighbourSpans of a cell inside the dense array (no wrapping, no edge), by its index: the 13 cells
/// are the next cell of its row, three of the next row and three of each of three rows of the next layer.
void interiorLaterSpans(const NeighborGrid& grid, std::int64_t q, Spans& spans) {
  const std::int64_t row = grid.dims[0], layer = grid.dims[0] * grid.dims[1];
  spans.clear();
  spans.push_back({grid.cell_start[q + 1], grid.cell_start[q + 2]});
  for (const std::int64_t first : {q + row - 1, q + layer - row - 1, q + layer - 1, q + layer + row - 1})
    spans.push_back({grid.cell_start[first], grid.cell_start[first + 3]});
}

/// The pairs of different owners within reach among the spheres of slots [slot_begin, slot_end) and their later
/// neighbour cells; each pair is found once. Without periodic axes the minimum image is the separation itself,
/// and is not worked out (kPeriodic false).
template <bool kPeriodic>
void findPairs(const NeighborGrid& grid, std::int64_t slot_begin, std::int64_t slot_end, double skin,
               const Periodicity& periodicity, std::vector<std::array<int, 2>>& found) {
  Spans spans;
  auto test = [&](int a, int s, const Vec3& pos_a, double radius_a) {
    const double reach = radius_a + grid.radius[s] + skin;
    const Vec3 d = grid.pos[s] - pos_a;
    if ((kPeriodic ? periodicity.minimumImage(d) : d).squaredNorm() < reach * reach) {
      const int i = grid.sorted[a], j = grid.sorted[s];
      found.push_back(i < j ? std::array{i, j} : std::array{j, i});
    }
  };
  for (std::int64_t q = slot_begin; q < slot_end; ++q) {
    const int first = grid.cell_start[q], last = grid.cell_start[q + 1];
    if (first == last) continue;
    const CellKey key = keyOfSlot(grid, q);
    if (isInterior(grid, key))
      interiorLaterSpans(grid, q, spans);
    else
      laterNeighbourSpans(grid, key, spans);
    for (int a = first; a < last; ++a) {
      const Vec3 pos_a = grid.pos[a];
      const double radius_a = grid.radius[a];
      const int owner_a = grid.owner[a];
      // A body's spheres have consecutive indices, so its spheres in a stretch of cell order are runs.
      auto testSpan = [&](int span_first, int span_last) {
        for (int s = span_first; s < span_last;)
          if (grid.owner[s] == owner_a) {
            s = grid.run_end[s];
          } else {
            test(a, s, pos_a, radius_a);
            ++s;
          }
      };
      testSpan(a + 1, last);  // the spheres after it in its own cell
      for (const auto& [span_first, span_last] : spans) testSpan(span_first, span_last);
    }
  }
}

/// The pairs as rows of ascending partners: a counting sort by the first sphere, then each (short) row sorted.
void assembleRows(int n, NeighborGrid& grid, PairList& out) {
  for (const auto& block : grid.found)
    for (const auto& [i, j] : block) ++out.row_start[i + 1];
  for (int i = 0; i < n; ++i) out.row_start[i + 1] += out.row_start[i];
  out.partner.resize(out.row_start[n]);
  std::vector<int>& fill = grid.fill;
  fill.assign(out.row_start.begin(), out.row_start.end() - 1);
  for (const auto& block : grid.found)
    for (const auto& [i, j] : block) out.partner[fill[i]++] = j;
  for (int i = 0; i < n; ++i)
    if (out.row_start[i + 1] - out.row_start[i] > 1)
      std::sort(out.partner.begin() + out.row_start[i], out.partner.begin() + out.row_start[i + 1]);
}

}  // namespace

void buildPairList(const std::vector<Vec3>& position, const std::vector<double>& radius,
                   const std::vector<int>& owner, double skin, int threads, PairList& out,
                   const Periodicity& periodicity, NeighborGrid* grid) {
  const ParallelRun on_openmp = [](int members, const std::function<void(int)>& job) {
#pragma omp parallel num_threads(members)
    job(omp_get_thread_num());
  };
  buildPairList(position, radius, owner, skin, threads > 0 ? threads : omp_get_max_threads(), on_openmp, out,
                periodicity, grid);
}

void buildPairList(const std::vector<Vec3>& position, const std::vector<double>& radius,
                   const std::vector<int>& owner, double skin, int members, const ParallelRun& run, PairList& out,
                   const Periodicity& periodicity, NeighborGrid* kept_grid) {
  const int n = static_cast<int>(position.size());
  out.row_start.assign(n + 1, 0);
  out.partner.clear();
  if (n == 0) return;
  NeighborGrid own_grid;
  NeighborGrid& grid = kept_grid ? *kept_grid : own_grid;
  binSpheres(position, radius, owner, skin, periodicity, grid);

  // Each thread takes a contiguous block of cells holding about n / nt spheres. Which pairs there are does not
  // depend on the blocks, and the rows are sorted, so the list is the same for any thread count.
  // Small lists are built on one thread: starting threads would cost more than the work.
  const int nt = n < 4096 ? 1 : std::max(1, members);
  grid.found.resize(nt);
  for (auto& block : grid.found) block.clear();
  auto search = [&](int t) {
    auto slotOfSphere = [&](std::int64_t s) {
      return std::lower_bound(grid.cell_start.begin(), grid.cell_start.end() - 1, static_cast<int>(s)) - grid.cell_start.begin();
    };
    const std::int64_t slot_begin = t == 0 ? 0 : slotOfSphere(std::int64_t(n) * t / nt);
    const std::int64_t slot_end = t == nt - 1 ? slotCount(grid) : slotOfSphere(std::int64_t(n) * (t + 1) / nt);
    if (periodicity.any())
      findPairs<true>(grid, slot_begin, slot_end, skin, periodicity, grid.found[t]);
    else
      findPairs<false>(grid, slot_begin, slot_end, skin, periodicity, grid.found[t]);
  };
  if (nt == 1)
    search(0);
  else
    run(nt, search);
  assembleRows(n, grid, out);
}

}  // namespace cubepack
