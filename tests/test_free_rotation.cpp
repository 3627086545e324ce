// Free rotation of a rigid asymmetric multi-sphere body (docs/physics.md §3: rotation with the full body-frame
// inertia). Without forces, kinetic energy and world-frame angular momentum are invariants; rotation about the
// axis of intermediate moment is unstable (the tennis-racket theorem), about the largest and smallest stable.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "cubepack/material.hpp"
#include "cubepack/shape.hpp"
#include "cubepack/simulation.hpp"

#include "support/tiny_world.hpp"

namespace cubepack {
namespace {

constexpr double kDensity = 2500.0;  // (kg/m^3)
constexpr double kOmega = 100.0;     // |omega| (rad/s)
// omega dt = 1e-3: a rotation splitting's energy and momentum errors scale as (omega dt)^2 ~ 1e-6 per
// oscillation and stay bounded, which the 1e-6 tolerances below check over 1e5 steps (16 turns).
constexpr double kTimeStep = 1e-5;   // (s)
constexpr long kSteps = 100000;

/// Four overlapping spheres of different radii, off axis: three well separated principal moments.
ShapeTemplate asymmetricBody() {
  ShapeSpec spec;
  spec.type = ShapeSpec::Type::Spheres;
  spec.centres = {Vec3(0, 0, 0), Vec3(0.005, 0, 0), Vec3(0, 0.004, 0), Vec3(0.001, 0.001, 0.003)};
  spec.radii = {0.003, 0.0025, 0.002, 0.0015};
  return makeTemplate(spec, kDensity, MassModel::Union);
}

struct Axes {
  std::array<int, 3> order;  // indices of the smallest, intermediate and largest principal moment
};

Axes sortAxes(const ShapeTemplate& body) {
  Axes a{{0, 1, 2}};
  std::sort(a.order.begin(), a.order.end(), [&](int i, int j) { return body.inertia[i] < body.inertia[j]; });
  return a;
}

SimulationSettings freeSettings() { return test_support::tinySettings(Material{}, kTimeStep); }

/// Angular velocity in the principal frame: orientation() maps shape frame -> world, shape_to_principal
/// maps shape frame -> principal frame.
Vec3 principalOmega(const Simulation& sim, const ShapeTemplate& body) {
  return body.shape_to_principal * (sim.orientation(0).conjugate() * sim.angularVelocity(0));
}

/// World-frame angular velocity whose principal-frame components are omega_p, with the body at identity
/// orientation (shape frame = world).
Vec3 worldFromPrincipal(const ShapeTemplate& body, const Vec3& omega_p) {
  return body.shape_to_principal.conjugate() * omega_p;
}

TEST(FreeRotation, BodyHasThreeDistinctMoments) {
  const ShapeTemplate body = asymmetricBody();
  const Axes ax = sortAxes(body);
  const double I1 = body.inertia[ax.order[0]], I2 = body.inertia[ax.order[1]], I3 = body.inertia[ax.order[2]];
  std::printf("  principal moments %.4e %.4e %.4e kg m^2\n", I1, I2, I3);
  // The instability test needs clearly distinct moments: 10% apart.
  EXPECT_GT(I2 / I1, 1.1);
  EXPECT_GT(I3 / I2, 1.1);
}

TEST(FreeRotation, EnergyAndAngularMomentumConserved) {
  const ShapeTemplate body = asymmetricBody();
  test_support::TinyWorld sim(freeSettings(), body);
  sim.add({.angular_velocity = Vec3(0.6, -0.48, 0.64) * kOmega});  // a generic tumbling, |omega| = 100 rad/s

  // Independent values at t = 0 from the template's moments.
  const Vec3 wp = principalOmega(sim, body);
  const double E_expected = 0.5 * wp.dot(body.inertia.cwiseProduct(wp));
  const Vec3 L_expected = body.shape_to_principal.conjugate() * Vec3(body.inertia.cwiseProduct(wp));
  const double E0 = sim.kineticEnergy();
  const Vec3 L0 = sim.angularMomentum(0);
  EXPECT_NEAR(E0 / E_expected, 1.0, 1e-9);
  EXPECT_NEAR((L0 - L_expected).norm() / L_expected.norm(), 0.0, 1e-9);

  double worst_E = 0, worst_L = 0;
  for (long k = 0; k < kSteps; k += 100) {
    sim.run(100);
    worst_E = std::max(worst_E, std::abs(sim.kineticEnergy() - E0) / E0);
    worst_L = std::max(worst_L, (sim.angularMomentum(0) - L0).norm() / L0.norm());
  }
  std::printf("  over %ld steps (omega dt = %.0e): max |dE|/E %.3e, max |dL|/|L| %.3e\n", kSteps,
              kOmega * kTimeStep, worst_E, worst_L);
  EXPECT_LT(worst_E, 1e-6);
  EXPECT_LT(worst_L, 1e-6);
  // The centre of mass stays put (no force).
  EXPECT_LT(sim.position(0).norm(), 1e-12);
}

/// Spin at kOmega about principal axis `axis` (0 smallest, 1 intermediate, 2 largest moment), perturbed by
/// 1e-3 of kOmega on the other two axes; returns the smallest value of omega_axis/kOmega over the run and the
/// largest angle between omega and that axis (rad), and the time of the first sign flip (or -1).
struct SpinHistory {
  double min_component = 1;
  double max_angle = 0;
  double flip_time = -1;
};

SpinHistory spinAbout(int axis, const ShapeTemplate& body) {
  const Axes ax = sortAxes(body);
  const int k = ax.order[axis];
  Vec3 wp = Vec3::Constant(1e-3 * kOmega);
  wp[k] = kOmega;
  test_support::TinyWorld sim(freeSettings(), body);
  sim.add({.angular_velocity = worldFromPrincipal(body, wp)});
  SpinHistory h;
  for (long s = 0; s < kSteps; s += 10) {
    sim.run(10);
    const Vec3 w = principalOmega(sim, body);
    h.min_component = std::min(h.min_component, w[k] / w.norm());
    h.max_angle = std::max(h.max_angle, std::acos(std::clamp(std::abs(w[k]) / w.norm(), 0.0, 1.0)));
    if (h.flip_time < 0 && w[k] < 0) h.flip_time = sim.time();
  }
  return h;
}

TEST(FreeRotation, IntermediateAxisUnstable) {
  const ShapeTemplate body = asymmetricBody();
  const Axes ax = sortAxes(body);
  const double I1 = body.inertia[ax.order[0]], I2 = body.inertia[ax.order[1]], I3 = body.inertia[ax.order[2]];
  // Linear growth rate of a perturbation about the intermediate axis.
  const double lambda = kOmega * std::sqrt((I2 - I1) * (I3 - I2) / (I1 * I3));
  const double period = 2 * kPi / kOmega;
  const SpinHistory h = spinAbout(1, body);
  std::printf("  intermediate axis: first flip of omega_2 at t = %.4f s = %.2f turns (growth time 1/lambda = "
              "%.2f turns), min omega_2/|omega| %.4f\n",
              h.flip_time, h.flip_time / period, 1 / lambda / period, h.min_component);
  // From 1e-3 the perturbation reaches order one after ~ln(1e3)/lambda; the flip must come within twice
  // that plus a period, and be a full flip (omega_2 near -|omega|: the separatrix orbit passes through it).
  ASSERT_GT(h.flip_time, 0.0) << "omega along the intermediate axis never changed sign";
  EXPECT_LT(h.flip_time, 2 * std::log(1e3) / lambda + period);
  EXPECT_LT(h.min_component, -0.9);
}

TEST(FreeRotation, LargestAndSmallestAxesStable) {
  const ShapeTemplate body = asymmetricBody();
  for (int axis : {0, 2}) {
    const SpinHistory h = spinAbout(axis, body);
    std::printf("  %s axis: largest angle between omega and the axis %.3e rad\n", axis == 0 ? "smallest" : "largest",
                h.max_angle);
    // Linear theory keeps the perturbation on an ellipse whose size is within a factor
    // sqrt(max/min of I_j (I_j - I_k)) of its initial 1.4e-3 rad; 0.02 rad (a few per cent of the direction)
    // is a generous bound that still fails at once for an unstable integrator or a wrong inertia.
    EXPECT_LT(h.max_angle, 0.02) << (axis == 0 ? "smallest" : "largest") << " axis";
    EXPECT_GT(h.min_component, 0.99);
  }
}

}  // namespace
}  // namespace cubepack
