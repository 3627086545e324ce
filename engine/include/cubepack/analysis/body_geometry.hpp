#pragma once
// The geometry of a body as the analysis sees it, placed by the body's pose, as three volumes:
// - its true solid (a box for a cube or cuboid, a ball for a sphere, the union of the element spheres for a
//   sphere cluster);
// - the convex hull of its element spheres (for a cube, the rounded cube that just fits the true one);
// - the union of its element spheres, interior ones included.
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
  double reach = 0;                  ///< largest distance from the centre of mass to a point of any of the three volumes (m)
  double volume = 0;                 ///< volume of the true solid (m^3)
  /// The hull of equal element spheres whose centres fill a box (every lattice of a cube, cuboid or sphere):
  /// the points within hull_radius of the box of half edges hull_core_half about hull_centre. NaN volume
  /// for any other cluster, whose hull the analysis does not compute.
  Vec3 hull_centre = Vec3::Zero();     ///< centre of the centres' box relative to the centre of mass (m)
  Vec3 hull_core_half = Vec3::Zero();  ///< half edges of the box the sphere centres span (m)
  double hull_radius = 0;              ///< the element spheres' radius (m)
  double hull_volume = 0;              ///< exact volume of the hull (m^3); NaN when it is not a rounded box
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
  /// Whether world point p lies in the convex hull of the element spheres (false when it is not computed).
  bool insideHull(const Vec3& p) const;
  /// Whether world point p lies in any element sphere.
  bool insideSphereUnion(const Vec3& p) const;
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
