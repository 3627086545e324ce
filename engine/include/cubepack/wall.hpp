#pragma once
// Plane walls, fixed or moving sinusoidally.
#include <cmath>

#include "cubepack/types.hpp"

namespace cubepack {

/// Sinusoidal motion u(t) = A sin(2 pi f t + phase) along a direction (PHYSICS.md §4).
struct SinusoidalMotion {
  Vec3 axis = Vec3::UnitZ();  ///< unit direction of motion (-)
  double amplitude = 0;       ///< A (m)
  double frequency = 0;       ///< f (Hz)
  double phase = 0;           ///< (rad)

  Vec3 displacement(double t) const { return axis * (amplitude * std::sin(2 * kPi * frequency * t + phase)); }
  Vec3 velocity(double t) const {
    return axis * (amplitude * 2 * kPi * frequency * std::cos(2 * kPi * frequency * t + phase));
  }
};

/// A plane wall: particles live on the side the normal points to.
struct PlaneWall {
  Vec3 point = Vec3::Zero();     ///< a point of the plane at rest (m)
  Vec3 normal = Vec3::UnitZ();   ///< unit normal into the particle side (-)
  SinusoidalMotion motion;       ///< zero amplitude: fixed
};

}  // namespace cubepack
