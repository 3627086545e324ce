#pragma once
// The container of a snapshot where it stands at the snapshot's time: floor height, cross-section and, for a
// periodic container, the images of a body across the x and y boundaries.
#include <vector>

#include "cubepack/snapshot.hpp"

namespace cubepack::analysis {

struct ContainerFrame {
  ContainerSpec::Type type = ContainerSpec::Type::Box;
  double floor = 0;     ///< floor height at the snapshot's time: floor_z + container_offset.z (m)
  double centre_x = 0;  ///< axis of the section at the snapshot's time (m)
  double centre_y = 0;  ///< (m)
  double width = 0;     ///< extent in x, box and periodic (m)
  double depth = 0;     ///< extent in y, box and periodic (m)
  double radius = 0;    ///< inner radius, cylinder (m)

  bool periodic() const { return type == ContainerSpec::Type::Periodic; }
  bool cylinder() const { return type == ContainerSpec::Type::Cylinder; }
  /// Whether (x, y) lies in the horizontal cross-section (always, in x and y, for a periodic container).
  bool insideSection(double x, double y) const;
  /// Horizontal cross-section area (m^2).
  double area() const;
  /// Corners (x, y) of the section's bounding rectangle (m); z of the results is 0.
  Vec3 sectionLo() const;
  Vec3 sectionHi() const;
  /// The point moved by whole periods into the periodic cell [lo, hi) in x and y; unchanged otherwise.
  Vec3 wrap(const Vec3& p) const;
  /// Horizontal shifts s for which p + s lies within `reach` of the section's bounding rectangle: images by
  /// whole periods for a periodic container (at most 9), just {0} for a walled one.
  std::vector<Vec3> imageShifts(const Vec3& p, double reach) const;
};

[[nodiscard]] ContainerFrame containerFrame(const Snapshot& snapshot);

}  // namespace cubepack::analysis
