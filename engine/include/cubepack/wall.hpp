#pragma once
// Walls (planes and the inside of cylinders), fixed or moving sinusoidally, and the motion of a whole container.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "cubepack/types.hpp"

namespace cubepack {

/// Sinusoidal motion u(t) = A sin(2 pi f t + phase) along a direction (docs/physics.md §4).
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

/// The inside of a cylinder: particles live within `radius` of its axis.
struct CylinderWall {
  Vec3 point = Vec3::Zero();   ///< a point of the axis at rest (m)
  Vec3 axis = Vec3::UnitZ();   ///< unit direction of the axis (-)
  double radius = 0.05;        ///< inner radius (m)
  SinusoidalMotion motion;     ///< zero amplitude: fixed
};

/// Motion of the whole container, added to every wall's own motion: a sum of sinusoids (one per vibration
/// axis, each with its phase) that starts at `start` with zero displacement and, at `end`, stops where it is.
struct ContainerMotion {
  std::vector<SinusoidalMotion> terms;
  double start = 0;                                        ///< (s)
  double end = std::numeric_limits<double>::infinity();    ///< (s)

  Vec3 displacement(double t) const {
    Vec3 u = Vec3::Zero();
    if (t <= start) return u;
    const double tau = std::min(t, end) - start;
    for (const SinusoidalMotion& m : terms) u += m.displacement(tau) - m.displacement(0);
    return u;
  }
  Vec3 velocity(double t) const {
    Vec3 v = Vec3::Zero();
    if (t <= start || t >= end) return v;
    for (const SinusoidalMotion& m : terms) v += m.velocity(t - start);
    return v;
  }
};

}  // namespace cubepack
