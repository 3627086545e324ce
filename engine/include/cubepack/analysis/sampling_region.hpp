#pragma once
// The sampling region of docs/physics.md §6: a box (or cylinder) inset from the side walls and the floor and ending
// below the bed's top surface, over which density, coordination, RDF and orientation are measured.
#include "cubepack/snapshot.hpp"

namespace cubepack::analysis {

struct SamplingRegionSettings {
  double side_inset = 2;   ///< distance from the side walls, in units of the length a (-); none if periodic
  double floor_inset = 2;  ///< distance above the floor (a)
  double top_inset = 2;    ///< distance below the bed height (a)
};

struct SamplingRegion {
  enum class Shape { Box, Cylinder };
  Shape shape = Shape::Box;
  Vec3 lo = Vec3::Zero();  ///< lower corner of the box, or of the cylinder's bounding box (m)
  Vec3 hi = Vec3::Zero();  ///< upper corner (m)
  double centre_x = 0;     ///< cylinder axis (m)
  double centre_y = 0;     ///< (m)
  double radius = 0;       ///< cylinder radius (m)
  bool periodic = false;   ///< the box spans the periodic cell in x and y: points are wrapped into it
  double bed_margin = 0;   ///< how far the bed reaches beyond the region on every face (its smallest inset) (m)

  bool empty() const;
  double volume() const;   ///< (m^3); 0 when empty
  bool contains(const Vec3& p) const;
  /// The region moved inwards by d on every face; a periodic box keeps its x-y extent (it has no x-y faces).
  SamplingRegion shrunk(double d) const;
};

[[nodiscard]] SamplingRegion boxRegion(const Vec3& lo, const Vec3& hi);
[[nodiscard]] SamplingRegion cylinderRegion(double centre_x, double centre_y, double radius, double z_lo, double z_hi);

/// The default region of a snapshot whose bed height above the floor is `bed_height` (m), with the length a (m).
[[nodiscard]] SamplingRegion samplingRegion(const Snapshot& snapshot, double bed_height, double a,
                                            const SamplingRegionSettings& settings = {});

}  // namespace cubepack::analysis
