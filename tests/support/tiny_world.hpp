#pragma once
// Small worlds built by hand for the physics tests: a sphere or a cube or two, maybe a floor, run for a while.
#include <algorithm>
#include <cmath>

#include "cubepack/material.hpp"
#include "cubepack/shape.hpp"
#include "cubepack/simulation.hpp"

namespace test_support {

using cubepack::Material;
using cubepack::Quat;
using cubepack::ShapeTemplate;
using cubepack::SimulationSettings;
using cubepack::Vec3;

/// A solid sphere of radius `radius` (m): one element, m = rho (4/3) pi R^3, I = (2/5) m R^2.
inline ShapeTemplate solidSphere(double radius, double density) {
  cubepack::ShapeSpec spec;
  spec.type = cubepack::ShapeSpec::Type::Sphere;
  spec.radius = radius;
  return cubepack::makeTemplate(spec, density, cubepack::MassModel::Solid);
}

/// A cube of edge `edge` (m) with `spheres_per_edge` element spheres along each edge, of the default radius.
inline ShapeTemplate cube(double edge, double density, cubepack::MassModel model, int spheres_per_edge = 4) {
  cubepack::ShapeSpec spec;
  spec.type = cubepack::ShapeSpec::Type::Cube;
  spec.sides = Vec3::Constant(edge);
  spec.spheres_per_edge = spheres_per_edge;
  return cubepack::makeTemplate(spec, density, model);
}

/// One thread (the results do not depend on the machine), no gravity, `material` for the particles and the
/// walls alike, time step `time_step` (s).
inline SimulationSettings tinySettings(const Material& material = Material{}, double time_step = 1e-5,
                                       const Vec3& gravity = Vec3::Zero()) {
  SimulationSettings s;
  s.material = material;
  s.wall_material = material;
  s.gravity = gravity;
  s.time_step = time_step;
  s.threads = 1;
  return s;
}

/// How a body starts (a BodyInit without the shape: a tiny world has one).
struct Start {
  Vec3 position = Vec3::Zero();          ///< centre of mass (m)
  Quat orientation = Quat::Identity();   ///< shape frame -> world
  Vec3 velocity = Vec3::Zero();          ///< (m/s)
  Vec3 angular_velocity = Vec3::Zero();  ///< world frame (rad/s)
};

/// A Simulation of bodies of one shape, with what the physics tests do to it.
class TinyWorld : public cubepack::Simulation {
 public:
  TinyWorld(const SimulationSettings& settings, const ShapeTemplate& shape) : Simulation(settings) {
    shape_ = addShape(shape);
  }

  /// The plane z = 0, normal +z; returns its wall index.
  int addFloor() { return addWall(cubepack::PlaneWall{}); }

  /// A body of the world's shape; returns its index.
  int add(const Start& start) {
    cubepack::BodyInit b;
    b.shape = shape_;
    b.position = start.position;
    b.orientation = start.orientation;
    b.velocity = start.velocity;
    b.angular_velocity = start.angular_velocity;
    return addBody(b);
  }

  /// A head-on impact of spheres of radius `radius` closing at `speed`, after 20 steps of free flight: with
  /// `on_floor`, the floor and one sphere falling on to it along -z; otherwise two spheres on the x axis, body 0
  /// moving +x and body 1 -x at speed/2 each.
  void addHeadOnImpact(bool on_floor, double radius, double speed) {
    if (on_floor) {
      addFloor();
      addFloorImpact(radius, Vec3(0, 0, -speed));
      return;
    }
    impact_on_floor_ = false;
    impact_radius_ = radius;
    const double gap = 20 * speed * settings().time_step;
    add({.position = Vec3(-radius - gap / 2, 0, 0), .velocity = Vec3(speed / 2, 0, 0)});
    add({.position = Vec3(radius + gap / 2, 0, 0), .velocity = Vec3(-speed / 2, 0, 0)});
  }
  /// A sphere of radius `radius` moving at `velocity` (downwards) that meets the floor z = 0 after 20 steps of
  /// free flight. (The floor is the caller's to add.)
  void addFloorImpact(double radius, const Vec3& velocity) {
    impact_on_floor_ = true;
    impact_radius_ = radius;
    add({.position = Vec3(0, 0, radius + 20 * -velocity.z() * settings().time_step), .velocity = velocity});
  }
  /// That impact's overlap, from the body positions alone (m; negative while apart).
  double impactOverlap() const {
    return impact_on_floor_ ? impact_radius_ - position(0).z()
                            : 2 * impact_radius_ - (position(1).x() - position(0).x());
  }
  /// That impact's speed of separation (m/s; negative while closing).
  double separationSpeed() const {
    return impact_on_floor_ ? velocity(0).z() : velocity(1).x() - velocity(0).x();
  }

  /// Step through that impact: until the bodies have touched and then been apart for 20 steps, for at most
  /// `max_steps` steps; returns whether they got that far.
  bool runThroughImpact(long max_steps) {
    bool touched = false;
    long apart = 0;
    return runUntil(
        [&] {
          const double d = impactOverlap();
          if (d > 0) touched = true;
          if (touched && d < 0) ++apart;
          return apart >= 20;
        },
        max_steps);
  }

  /// Run for `seconds` of simulated time, in whole steps.
  void runFor(double seconds) { run(stepsIn(seconds)); }
  /// Run for `seconds` in blocks of `steps_per_block` steps (the last one shorter if need be), calling
  /// `after_block()` after each.
  template <class AfterBlock>
  void runFor(double seconds, long steps_per_block, AfterBlock&& after_block) {
    for (long left = stepsIn(seconds); left > 0; left -= steps_per_block) {
      run(std::min(left, steps_per_block));
      after_block();
    }
  }
  /// Step until `done()`, asked after every step, says so, for at most `max_steps` steps; returns whether it did.
  template <class Done>
  bool runUntil(Done&& done, long max_steps) {
    for (long k = 0; k < max_steps; ++k) {
      step();
      if (done()) return true;
    }
    return false;
  }

 private:
  long stepsIn(double seconds) const { return std::lround(seconds / settings().time_step); }

  int shape_ = 0;
  bool impact_on_floor_ = false;
  double impact_radius_ = 0;
};

}  // namespace test_support
