#pragma once
// The container a bed is poured into (docs/physics.md §4), described at rest; it may vibrate as a whole.
namespace cubepack {

struct ContainerSpec {
  enum class Type {
    Box,       ///< a floor and four side walls
    Cylinder,  ///< a floor and a cylindrical side wall about the z axis
    Periodic,  ///< a floor, periodic in x and y (no side walls)
  };
  Type type = Type::Box;
  double width = 0.1;     ///< extent in x (m), box and periodic; x in [-width/2, width/2]
  double depth = 0.1;     ///< extent in y (m), box and periodic; y in [-depth/2, depth/2]
  double diameter = 0.1;  ///< inner diameter (m), cylinder, centred on x = y = 0
  double floor_z = 0;     ///< height of the floor at rest (m)

  /// Horizontal cross-section area (m^2).
  double area() const {
    return type == Type::Cylinder ? 3.14159265358979323846 * diameter * diameter / 4 : width * depth;
  }
};

}  // namespace cubepack
