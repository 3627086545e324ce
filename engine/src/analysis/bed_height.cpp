#include "cubepack/analysis/bed_height.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <omp.h>

#include "cubepack/analysis/body_grid.hpp"
#include "cubepack/analysis/container_frame.hpp"

namespace cubepack::analysis {

BedHeight bedHeight(const Snapshot& snapshot, double a, const BedHeightSettings& settings, int threads) {
  BedHeight result;
  const ContainerFrame frame = containerFrame(snapshot);
  const Vec3 lo = frame.sectionLo(), hi = frame.sectionHi();
  const double target = std::max(settings.column_width * a, 1e-300);
  const int nx = std::max(1, static_cast<int>(std::lround((hi.x() - lo.x()) / target)));
  const int ny = std::max(1, static_cast<int>(std::lround((hi.y() - lo.y()) / target)));
  const double wx = (hi.x() - lo.x()) / nx, wy = (hi.y() - lo.y()) / ny;
  result.column_width_x = wx;
  result.column_width_y = wy;

  const std::vector<ShapeGeometry> shapes = shapeGeometries(snapshot);
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<PlacedBody> bodies = placeBodies(snapshot, shapes, Vec3(lo.x(), lo.y(), -inf), Vec3(hi.x(), hi.y(), inf));
  // One grid cell per column, unbounded in z.
  const BodyGrid grid(bodies, Vec3(lo.x(), lo.y(), 0), Vec3(hi.x(), hi.y(), 1), Vec3(wx, wy, 2));

  const int p = std::max(1, settings.probes_per_column);
  const int columns = nx * ny;
  std::vector<double> top(columns, 0);
  std::vector<char> counted(columns, 0), hit(columns, 0);
#pragma omp parallel for num_threads(threads > 0 ? threads : omp_get_max_threads()) schedule(static)
  for (int c = 0; c < columns; ++c) {
    const int i = c % nx, j = c / nx;
    const std::span<const int> candidates = grid.cell(Eigen::Vector3i(i, j, 0));
    double best = -inf;
    for (int u = 0; u < p; ++u)
      for (int v = 0; v < p; ++v) {
        const double x = lo.x() + (i + (u + 0.5) / p) * wx, y = lo.y() + (j + (v + 0.5) / p) * wy;
        if (!frame.insideSection(x, y)) continue;
        counted[c] = 1;
        for (int e : candidates) best = std::max(best, bodies[e].topOnVerticalLine(x, y));
      }
    hit[c] = best > -inf;
    top[c] = hit[c] ? std::max(0.0, best - frame.floor) : 0.0;
  }
  double sum = 0;
  for (int c = 0; c < columns; ++c) {
    if (!counted[c]) continue;
    ++result.columns;
    if (!hit[c]) ++result.empty_columns;
    sum += top[c];
    result.max_height = std::max(result.max_height, top[c]);
  }
  result.height = result.columns > 0 ? sum / result.columns : 0;
  return result;
}

}  // namespace cubepack::analysis
