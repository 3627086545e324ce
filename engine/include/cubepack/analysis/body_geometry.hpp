#pragma once
// The geometry of a body as the analysis sees it: its true solid (a box for a cube or cuboid, a ball for a
// sphere, the union of the element spheres for a sphere cluster) and its sphere envelope (the union of all its
// element spheres, interior ones included), placed by the body's pose.
#include <vector>

#include "cubepack/snapshot.hpp"

namespace cubepack::analysis {

/// A template's geometry in the shape frame, with the centre of mass as origin.
struct ShapeGeometry {
  enum class Kind { Box, Ball, Cluster };
  Kind kind = Kind::Box;
  Vec3 half_sides = Vec3::Zero();    ///< box half edges (m)
  double ball_radius = 0;            ///< ball radius (m)
  Vec3 solid_centre = Vec3::Zero();  ///< centre of the box or ball relative to the centre of mass (m)
  std::vector<Vec3> sphere_centres;  ///< element sphere centres relative to the centre of mass, shape frame (m)
  std::vector<double> sphere_radii;  ///< (m)
  double reach = 0;                  ///< largest distance from the centre of mass to a point of solid or envelope (m)
  double volume = 0;                 ///< volume of the true solid (m^3)
  double length = 0;                 ///< the length a: the cube edge, else the solid's bounding diameter (m)
};

[[nodiscard]] ShapeGeometry shapeGeometry(const ShapeTemplate& shape);

/// The length a that scales every inset and distance of the analysis: the largest, over the templates some body
/// uses, of the cube edge (for a cube) or the true solid's bounding diameter (any other shape) (m); 0 if no body.
[[nodiscard]] double lengthScale(const Snapshot& snapshot);

/// A body (or a periodic image of it) in the world.
struct PlacedBody {
  int body = 0;                      ///< index in the snapshot
  const ShapeGeometry* shape = nullptr;
  Vec3 centre = Vec3::Zero();        ///< centre of mass, image shift included (m)
  Mat3 rotation = Mat3::Identity();  ///< shape frame -> world

  /// Whether world point p lies in the true solid (point in box in the shape frame, etc.).
  bool insideSolid(const Vec3& p) const;
  /// Whether world point p lies in any element sphere.
  bool insideEnvelope(const Vec3& p) const;
  /// Height of the highest point of the true solid on the vertical line through (x, y) (m); -infinity if none.
  double topOnVerticalLine(double x, double y) const;
};

/// The bodies, and for a periodic container their images, whose reach comes within the box [lo, hi] (in x and
/// y the comparison is against the box widened by each body's reach; likewise in z).
[[nodiscard]] std::vector<PlacedBody> placeBodies(const Snapshot& snapshot, const std::vector<ShapeGeometry>& shapes,
                                                  const Vec3& lo, const Vec3& hi);

/// shapeGeometry of every template of the snapshot, by template id.
[[nodiscard]] std::vector<ShapeGeometry> shapeGeometries(const Snapshot& snapshot);

}  // namespace cubepack::analysis
