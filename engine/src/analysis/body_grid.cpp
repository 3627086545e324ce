#include "cubepack/analysis/body_grid.hpp"

#include <algorithm>
#include <cmath>

namespace cubepack::analysis {

BodyGrid::BodyGrid(const std::vector<PlacedBody>& bodies, const Vec3& lo, const Vec3& hi, const Vec3& cell) : lo_(lo) {
  for (int k = 0; k < 3; ++k) {
    const double extent = std::max(hi[k] - lo[k], 0.0);
    n_[k] = std::max(1, static_cast<int>(std::floor(extent / cell[k])));
    size_[k] = extent > 0 ? extent / n_[k] : 1.0;
  }
  const std::size_t cells = static_cast<std::size_t>(n_.x()) * n_.y() * n_.z();
  // Counting pass, then fill: entries of each cell in ascending body order, independent of threads.
  std::vector<Eigen::Vector3i> first(bodies.size()), last(bodies.size());
  std::vector<bool> inside(bodies.size(), false);
  start_.assign(cells + 1, 0);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const double r = bodies[b].shape->reach;
    bool in = true;
    for (int k = 0; k < 3; ++k) {
      const double c0 = (bodies[b].centre[k] - r - lo_[k]) / size_[k], c1 = (bodies[b].centre[k] + r - lo_[k]) / size_[k];
      if (c1 < 0 || c0 >= n_[k]) in = false;
      first[b][k] = std::clamp(static_cast<int>(std::floor(c0)), 0, n_[k] - 1);
      last[b][k] = std::clamp(static_cast<int>(std::floor(c1)), 0, n_[k] - 1);
    }
    inside[b] = in;
  }
  auto forCells = [&](std::size_t b, auto&& f) {
    for (int i = first[b].x(); i <= last[b].x(); ++i)
      for (int j = first[b].y(); j <= last[b].y(); ++j)
        for (int k = first[b].z(); k <= last[b].z(); ++k) f((static_cast<std::size_t>(k) * n_.y() + j) * n_.x() + i);
  };
  for (std::size_t b = 0; b < bodies.size(); ++b)
    if (inside[b]) forCells(b, [&](std::size_t c) { ++start_[c + 1]; });
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  entries_.resize(start_[cells]);
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (std::size_t b = 0; b < bodies.size(); ++b)
    if (inside[b]) forCells(b, [&](std::size_t c) { entries_[fill[c]++] = static_cast<int>(b); });
}

Eigen::Vector3i BodyGrid::cellOf(const Vec3& p) const {
  Eigen::Vector3i c;
  for (int k = 0; k < 3; ++k) c[k] = std::clamp(static_cast<int>(std::floor((p[k] - lo_[k]) / size_[k])), 0, n_[k] - 1);
  return c;
}

std::span<const int> BodyGrid::cell(const Eigen::Vector3i& c) const {
  const std::size_t id = (static_cast<std::size_t>(c.z()) * n_.y() + c.y()) * n_.x() + c.x();
  return {entries_.data() + start_[id], entries_.data() + start_[id + 1]};
}

std::span<const int> BodyGrid::candidates(const Vec3& p) const {
  for (int k = 0; k < 3; ++k) {
    const double u = (p[k] - lo_[k]) / size_[k];
    if (u < 0 || u > n_[k]) return {};
  }
  return cell(cellOf(p));
}

}  // namespace cubepack::analysis
