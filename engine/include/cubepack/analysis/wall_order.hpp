#pragma once
// Order against the distance from the container's walls (docs/analysis.md, "Order near the walls"). Beyond
// random close packing a vibrated bed of cubes densifies by ordering from the walls inward: cubes next to a
// wall lie with a face on it, in columns, and the order spreads layer by layer. One P4 for the whole sampling
// region does not show where the order is; this profile does, layer by layer (of width a/2) from the side walls
// and from the floor.
#include <vector>

#include "cubepack/analysis/orientation_order.hpp"
#include "cubepack/snapshot.hpp"

namespace cubepack::analysis {

struct WallOrderSettings {
  double layer_width = 0.5;        ///< width of a layer, in particle sizes a (-)
  double alignment_angle = 0.17453292519943295;  ///< a face counts as lying on the wall within this angle (rad)
};

/// The cubes whose centres lie at one distance from a wall.
struct WallOrderLayer {
  double distance = 0;   ///< the layer's middle: distance of the cube centres from the wall (m)
  int cubes = 0;         ///< cubes whose centre lies in the layer (-)
  double p4 = kNaN;      ///< their cubatic order parameter (-)
  double aligned = kNaN; ///< fraction of them with a face within the alignment angle of the wall's plane (-)
};

struct WallOrderProfile {
  double layer_width = 0;                 ///< (m)
  double alignment_angle = 0;             ///< (rad)
  /// From the nearest side wall (a box's four planes, a cylinder's mantle), for the cubes below the bed
  /// height, out to the middle of the section; empty for a periodic container, which has no side walls.
  std::vector<WallOrderLayer> side;
  /// From the floor up to the bed height, every cube.
  std::vector<WallOrderLayer> floor;
};

/// The fraction of randomly oriented cubes that count as aligned with a given plane: a cube's three face
/// normals are orthogonal, so at most one lies within `angle` (< 45 deg) of the plane's normal, and each does
/// with probability 1 - cos(angle): 3 (1 - cos(angle)).
[[nodiscard]] double randomAlignedFraction(double angle);

/// The aligned fraction of the cubes of the layers nearer the wall than `distance` (m); NaN without cubes.
[[nodiscard]] double alignedWithin(const std::vector<WallOrderLayer>& layers, double distance);

/// The profile of a snapshot's cubes (other shapes are skipped); `a` the particle size, `bed_height` above the
/// floor (m).
[[nodiscard]] WallOrderProfile wallOrderProfile(const Snapshot& snapshot, double a, double bed_height,
                                                const WallOrderSettings& settings = {});

}  // namespace cubepack::analysis
