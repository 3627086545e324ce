#pragma once
// A uniform cell grid over placed bodies: each body is listed in every cell its reach overlaps, so a point's
// candidates are the entries of the one cell that holds it. Building and querying cost O(bodies + cells).
#include <span>
#include <vector>

#include "cubepack/analysis/body_geometry.hpp"

namespace cubepack::analysis {

class BodyGrid {
 public:
  /// Cells of edge at least `cell` (per axis, m) tiling the box [lo, hi]; bodies outside it are left out.
  BodyGrid(const std::vector<PlacedBody>& bodies, const Vec3& lo, const Vec3& hi, const Vec3& cell);

  /// Indices into the bodies given at construction whose reach may contain p; empty outside the box.
  std::span<const int> candidates(const Vec3& p) const;
  /// The cell holding p along each axis (clamped to the grid).
  Eigen::Vector3i cellOf(const Vec3& p) const;
  std::span<const int> cell(const Eigen::Vector3i& c) const;
  const Eigen::Vector3i& cellCount() const { return n_; }

 private:
  Vec3 lo_, size_;
  Eigen::Vector3i n_;
  std::vector<int> start_;  // cell c holds entries_[start_[c] .. start_[c+1])
  std::vector<int> entries_;
};

}  // namespace cubepack::analysis
