// Rolling friction (docs/physics.md §2, constant directional torque M_r = -mu_r Rbar |F_cn| w_t/|w_t|).
//
// A solid sphere rolling without slip on a floor: friction f at the contact and the rolling torque give
//   m dv/dt = f,   I d(omega)/dt = -R f - mu_r R m g,   v = omega R,
// so (I + m R^2) d(omega)/dt = -mu_r R m g and the sphere decelerates at a = (5/7) mu_r g (I = 2/5 m R^2,
// Rbar = R for a wall, |F_cn| = m g at rest vertically).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "cubepack/contact_model.hpp"
#include "cubepack/material.hpp"
#include "cubepack/shape.hpp"
#include "cubepack/simulation.hpp"

#include "support/tiny_world.hpp"

namespace cubepack {
namespace {

constexpr double kRadius = 0.005;    // (m)
constexpr double kDensity = 2500.0;  // (kg/m^3)
constexpr double kG = 9.81;          // (m/s^2)

/// Least-squares slope of y(x).
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) mx += x[i], my += y[i];
  mx /= x.size();
  my /= y.size();
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  return sxy / sxx;
}

TEST(RollingFriction, SphereDeceleratesAtFiveSeventhsMuRG) {
  const double mu_r = 0.01;
  Material material;  // default E = 1e7 Pa, sigma = 0.29, c_n = c_t = 0.3
  material.density = kDensity;
  material.sliding_friction = 0.5;  // needed |f|/N = (2/7) mu_r = 0.003: far from sliding
  material.rolling_friction = mu_r;
  material.restitution.reset();

  const ShapeTemplate sphere = test_support::solidSphere(kRadius, kDensity);
  const double m = sphere.mass;

  // Start at the static Hertz overlap, m g = (4/3) E* sqrt(R) delta^(3/2): delta_s = 8.5 um = 0.17% of R,
  // so no vertical transient worth the name, and the lever arm R - delta_s changes a by < 0.2%.
  const PairParameters pp = pairParameters(material, material);
  const double delta_s = std::pow(m * kG / ((4.0 / 3.0) * pp.E_star * std::sqrt(kRadius)), 2.0 / 3.0);

  // The resting contact's normal period 2 pi sqrt(m/k), k = (3/2) F/delta_s, is 4.8 ms: 1e-5 s resolves
  // it (and the tangential spring, of like stiffness) with ~500 steps.
  test_support::TinyWorld sim(test_support::tinySettings(material, 1e-5, Vec3(0, 0, -kG)), sphere);
  sim.addFloor();
  const double v0 = 0.05;  // (m/s): with a = 0.070 m/s^2 the sphere stops after 0.71 s
  sim.add({.position = Vec3(0, 0, kRadius - delta_s),
           .velocity = Vec3(v0, 0, 0),
           .angular_velocity = Vec3(0, v0 / kRadius, 0)});  // rolling on +x: omega along +y

  // The first 0.1 s lets the tangential spring load (its transient is damped within a few ms); the slope is
  // fitted over 0.1-0.5 s, while v falls from 0.043 to 0.015 m/s, well before the stop.
  std::vector<double> t, v, slip;
  sim.runFor(0.5, 100, [&] {
    if (sim.time() < 0.1) return;
    t.push_back(sim.time());
    v.push_back(sim.velocity(0).x());
    slip.push_back(sim.velocity(0).x() - sim.angularVelocity(0).y() * kRadius);
  });
  const double a_measured = -slope(t, v);
  const double a_expected = 5.0 / 7.0 * mu_r * kG;
  double max_slip = 0;
  for (double s : slip) max_slip = std::max(max_slip, std::abs(s));
  std::printf("  deceleration %.6f m/s^2 (ref %.6f), v(0.5 s) %.5f m/s, largest |v - omega R| %.3e m/s\n",
              a_measured, a_expected, v.back(), max_slip);
  // 2%: the lever-arm effect is < 0.2% and the fit over 4000 samples averages out the spring's residual
  // oscillation; a wrong inertia (I + m R^2 vs I) or a torque on the wrong radius moves a by > 10%.
  EXPECT_NEAR(a_measured / a_expected, 1.0, 0.02);
  // Rolling without slip: the contact point's speed stays a tiny fraction of v (the 0.17% lever-arm
  // mismatch, 8e-5 m/s at most, plus the spring's elastic creep).
  EXPECT_LT(max_slip, 0.01 * v0);
  // Still rolling forward at the end of the window.
  EXPECT_GT(v.back(), 0.0);
}

}  // namespace
}  // namespace cubepack
