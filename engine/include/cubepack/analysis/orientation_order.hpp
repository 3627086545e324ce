#pragma once
// Orientational order of cubes (docs/physics.md §6): tilt of the axis nearest z, the cubatic order parameter P4 and
// the nematic order parameter S2 of the axes nearest z.
#include <array>
#include <limits>
#include <vector>

#include "cubepack/snapshot.hpp"

namespace cubepack::analysis {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct OrientationOrder {
  std::vector<int> bodies;        ///< the cubes measured (body indices) (-)
  std::vector<double> tilt;       ///< per cube: angle between z and its axis nearest z, in [0, 54.74 deg] (rad)
  // NaN when no cube was measured (an empty region has no order, not zero order).
  double mean_tilt = kNaN;        ///< (rad)
  double p4 = kNaN;               ///< cubatic order parameter, max over unit n (-)
  Vec3 cubatic_director = Vec3::UnitZ();  ///< the maximising n (-)
  double s2 = kNaN;               ///< largest eigenvalue of Q over the axes nearest z (-)
  Vec3 nematic_director = Vec3::UnitZ();  ///< its eigenvector (-)
};

/// The three edge directions of a cube in the world: the columns of its orientation (shape frame -> world).
[[nodiscard]] std::array<Vec3, 3> cubeAxes(const Quat& orientation);

/// The angle between z and the nearest of the three axes (rad).
[[nodiscard]] double tiltFromZ(const Quat& orientation);

/// P4 = max over unit n of (1/(14N)) sum_i sum_k [35 (u_ik.n)^4 - 30 (u_ik.n)^2 + 3] over the orientations;
/// `director` receives the maximising n. See docs/analysis.md for the maximisation.
[[nodiscard]] double cubaticOrder(const std::vector<Quat>& orientations, Vec3* director = nullptr);

/// S2: largest eigenvalue of Q = (1/N) sum (3/2 u u^T - 1/2 I) over each orientation's axis nearest z.
[[nodiscard]] double nematicOrder(const std::vector<Quat>& orientations, Vec3* director = nullptr);

/// Order of the listed bodies that are cubes (other shapes are skipped).
[[nodiscard]] OrientationOrder orientationOrder(const Snapshot& snapshot, const std::vector<int>& bodies);

}  // namespace cubepack::analysis
