#include "cubepack/analysis/radial_distribution.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "cubepack/analysis/container_frame.hpp"

namespace cubepack::analysis {

RadialDistribution radialDistribution(const Snapshot& snapshot, const SamplingRegion& region, double a,
                                      const RdfSettings& settings, int threads) {
  RadialDistribution result;
  const ContainerFrame frame = containerFrame(snapshot);
  double r_max = settings.r_max * a;
  // A neighbour must not be met through two images: keep r_max within half the periodic cell.
  if (frame.periodic()) r_max = std::min({r_max, 0.5 * frame.width, 0.5 * frame.depth});
  const int bins = std::max(1, static_cast<int>(std::lround(r_max / (settings.bin_width * a))));
  const double dr = r_max / bins;
  result.bin_width = dr;
  result.r.resize(bins);
  for (int k = 0; k < bins; ++k) result.r[k] = (k + 0.5) * dr;
  // g is undefined, not zero, until a reference exists: NaN (null in summary.json) for a region too small.
  result.g.assign(bins, std::numeric_limits<double>::quiet_NaN());
  result.g_error.assign(bins, std::numeric_limits<double>::quiet_NaN());
  result.counts.assign(bins, 0);
  if (region.empty() || !(r_max > 0)) return result;

  const int n = snapshot.bodyCount();
  const SamplingRegion inner = region.shrunk(std::max(0.0, r_max - region.bed_margin));
  std::vector<char> reference(n, 0);
  std::vector<int> references;
  for (int b = 0; b < n; ++b) {
    const Vec3 x = frame.wrap(snapshot.position[b]);
    if (region.contains(x)) ++result.region_bodies;
    if (inner.contains(x)) {
      reference[b] = 1;
      references.push_back(b);
    }
  }
  result.reference_bodies = static_cast<int>(references.size());
  if (result.region_bodies < 2 || references.empty()) return result;

  // Candidate neighbours: centres (and periodic images) within r_max of the region, binned on cells of edge
  // >= r_max, so a reference's neighbours lie in the 27 cells about its own.
  const Vec3 lo = region.lo - Vec3::Constant(r_max), hi = region.hi + Vec3::Constant(r_max);
  std::vector<Vec3> point;
  std::vector<int> owner;
  for (int b = 0; b < n; ++b) {
    const Vec3& x = snapshot.position[b];
    for (const Vec3& s : frame.imageShifts(x, r_max)) {
      const Vec3 p = x + s;
      if ((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all()) {
        point.push_back(p);
        owner.push_back(b);
      }
    }
  }
  Eigen::Vector3i cells;
  Vec3 size;
  for (int k = 0; k < 3; ++k) {
    cells[k] = std::max(1, static_cast<int>(std::floor((hi[k] - lo[k]) / r_max)));
    size[k] = (hi[k] - lo[k]) / cells[k];
  }
  auto cellOf = [&](const Vec3& p) {
    Eigen::Vector3i c;
    for (int k = 0; k < 3; ++k) c[k] = std::clamp(static_cast<int>(std::floor((p[k] - lo[k]) / size[k])), 0, cells[k] - 1);
    return c;
  };
  auto cellId = [&](const Eigen::Vector3i& c) { return (static_cast<long>(c.z()) * cells.y() + c.y()) * cells.x() + c.x(); };
  const long cell_count = static_cast<long>(cells.x()) * cells.y() * cells.z();
  std::vector<long> start(cell_count + 1, 0);
  for (const Vec3& p : point) ++start[cellId(cellOf(p)) + 1];
  for (long c = 0; c < cell_count; ++c) start[c + 1] += start[c];
  std::vector<int> sorted(point.size());
  std::vector<long> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < point.size(); ++i) sorted[fill[cellId(cellOf(point[i]))]++] = static_cast<int>(i);

  // Pair counts, and for their variance the same counts weighted by how often the pair is met: once from each
  // end that is a reference (integer sums: the same for any thread count).
  std::vector<long> counts(bins, 0), weights(bins, 0);
  const int refs = static_cast<int>(references.size());
#pragma omp parallel num_threads(threads > 0 ? threads : omp_get_max_threads())
  {
    std::vector<long> my_counts(bins, 0), my_weights(bins, 0);
#pragma omp for schedule(static)
    for (int q = 0; q < refs; ++q) {
      const int b = references[q];
      const Vec3 x = frame.wrap(snapshot.position[b]);
      const Eigen::Vector3i c = cellOf(x);
      for (int i = std::max(0, c.x() - 1); i <= std::min(cells.x() - 1, c.x() + 1); ++i)
        for (int j = std::max(0, c.y() - 1); j <= std::min(cells.y() - 1, c.y() + 1); ++j)
          for (int k = std::max(0, c.z() - 1); k <= std::min(cells.z() - 1, c.z() + 1); ++k) {
            const long id = cellId(Eigen::Vector3i(i, j, k));
            for (long e = start[id]; e < start[id + 1]; ++e) {
              const int p = sorted[e];
              if (owner[p] == b) continue;
              const double r = (point[p] - x).norm();
              if (r >= r_max) continue;
              const int bin = std::min(bins - 1, static_cast<int>(r / dr));
              ++my_counts[bin];
              my_weights[bin] += 1 + reference[owner[p]];
            }
          }
    }
#pragma omp critical
    for (int k = 0; k < bins; ++k) {
      counts[k] += my_counts[k];
      weights[k] += my_weights[k];
    }
  }
  // Given a reference, the other centres are (for an ideal gas) uniform at the region's number density, and a
  // shell about a reference lies wholly inside the region or the bed about it: expected count = (N - 1)/V x
  // shell volume.
  result.number_density = (result.region_bodies - 1) / region.volume();
  for (int k = 0; k < bins; ++k) {
    const double shell = 4.0 / 3.0 * kPi * (std::pow((k + 1) * dr, 3) - std::pow(k * dr, 3));
    const double expected = refs * result.number_density * shell;
    result.counts[k] = counts[k];
    result.g[k] = counts[k] / expected;
    result.g_error[k] = std::sqrt(static_cast<double>(weights[k])) / expected;
  }
  return result;
}

}  // namespace cubepack::analysis
