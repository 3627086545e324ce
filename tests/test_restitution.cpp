// Coefficient of restitution of the delta^(1/4) dashpot (docs/physics.md §2, normal damping) and the map between
// c_n and e (damping_from_restitution.hpp).
//
// With F = K delta^(3/2) + 3 c_n sqrt(mbar K) delta^(1/4) d(delta)/dt (K = (4/3) E* sqrt(Rbar)), scaling
// the overlap and time turns the collision into x'' = -x^(3/2) - 3 c_n x^(1/4) x', x(0) = 0, x'(0) = 1, with
// the force clamped at zero: e depends on c_n only, not on speed, mass or stiffness. The test integrates that
// equation itself (RK4) as an independent reference for restitutionFromDamping.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "cubepack/contact_model.hpp"
#include "cubepack/damping_from_restitution.hpp"
#include "cubepack/material.hpp"
#include "cubepack/shape.hpp"
#include "cubepack/simulation.hpp"

#include "support/tiny_world.hpp"

namespace cubepack {
namespace {

constexpr double kRadius = 0.005;    // (m)
constexpr double kDensity = 2500.0;  // (kg/m^3)
constexpr double kYoungs = 1e9;      // (Pa): delta_max/R = 4.6% at 5 m/s, 0.2% at 0.1 m/s on a wall

/// Restitution of the scaled collision, by RK4 with step h; the contact ends when the clamped total force
/// first reaches zero while unloading (or the overlap does), after which the motion is force-free.
double referenceRestitution(double c_n, double h = 2e-4) {
  auto accel = [c_n](double x, double v) {
    const double xp = std::max(x, 0.0);
    const double f = std::pow(xp, 1.5) + 3.0 * c_n * std::pow(xp, 0.25) * v;
    return -std::max(f, 0.0);
  };
  double x = 0, v = 1, t = 0;
  while (true) {
    const double k1x = v, k1v = accel(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = accel(x + h * k3x, v + h * k3v);
    x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    t += h;
    if (t > 10 * h && (x <= 0 || accel(x, v) >= 0)) return -v;
  }
}

Material dampedMaterial() {
  Material m;
  m.density = kDensity;
  m.youngs_modulus = kYoungs;
  m.poisson_ratio = 0.29;
  m.sliding_friction = 0.3;  // head-on: no tangential motion
  m.rolling_friction = 0.0;
  m.damping_normal = 0.3;
  m.damping_tangential = 0.3;
  m.restitution.reset();
  return m;
}

/// Head-on impact at approach speed v; returns separation speed / v, measured once the bodies are apart.
double measureRestitution(const Material& material, bool wall, double v) {
  const ShapeTemplate sphere = test_support::solidSphere(kRadius, kDensity);
  const double m = sphere.mass;
  const PairParameters pp = pairParameters(material, material);
  const double R_bar = wall ? kRadius : kRadius / 2;
  const double m_bar = wall ? m : m / 2;
  // Elastic contact time (test_hertz_impact.cpp); the damped contact is shorter, and 1000 steps per elastic
  // contact resolve it with > 800 steps.
  const double delta_max = std::pow(15.0 * m_bar * v * v / (16.0 * pp.E_star * std::sqrt(R_bar)), 0.4);
  const double t_c = 2.943275 * delta_max / v;

  test_support::TinyWorld sim(test_support::tinySettings(material, t_c / 1000), sphere);
  sim.addHeadOnImpact(wall, kRadius, v);
  EXPECT_TRUE(sim.runThroughImpact(4000)) << "the collision did not finish";
  return sim.separationSpeed() / v;
}

TEST(Restitution, ReferenceIntegratorConverged) {
  // The reference is converged in h to < 1e-6 (halving h changes it by less), and gives e = 1 for c_n = 0.
  for (double c : {0.1, 0.3, 0.6}) EXPECT_NEAR(referenceRestitution(c, 2e-4), referenceRestitution(c, 1e-4), 1e-6);
  EXPECT_NEAR(referenceRestitution(0.0), 1.0, 1e-6);
}

TEST(Restitution, MapMatchesScaledCollision) {
  // restitutionFromDamping integrates the same scaled equation: 1e-3 leaves room for a different (coarser)
  // integrator but catches any wrong constant (a factor 2 in the dashpot moves e by > 10%).
  for (double c : {0.05, 0.1, 0.3, 0.6, 1.0}) {
    const double e = restitutionFromDamping(c);
    std::printf("  c_n = %.2f: restitutionFromDamping %.6f, reference %.6f\n", c, e, referenceRestitution(c));
    EXPECT_NEAR(e / referenceRestitution(c), 1.0, 1e-3) << "c_n = " << c;
  }
  EXPECT_NEAR(restitutionFromDamping(0.0), 1.0, 1e-9);
}

TEST(Restitution, RoundTrip) {
  // dampingFromRestitution inverts restitutionFromDamping; 1e-4 relative is a root-finding tolerance, far
  // below any physical effect. e is monotone decreasing in c_n, and e = 1 maps to c_n = 0.
  double previous = 1.0 + 1e-12;
  for (double c : {0.01, 0.05, 0.1, 0.2, 0.3, 0.5, 0.8, 1.2}) {
    const double e = restitutionFromDamping(c);
    EXPECT_LT(e, previous) << "c_n = " << c;
    previous = e;
    EXPECT_NEAR(dampingFromRestitution(e) / c, 1.0, 1e-4) << "c_n = " << c;
  }
  for (double e : {0.2, 0.3, 0.5, 0.7, 0.9, 0.99})
    EXPECT_NEAR(restitutionFromDamping(dampingFromRestitution(e)), e, 1e-4 * e) << "e = " << e;
  EXPECT_NEAR(dampingFromRestitution(1.0), 0.0, 1e-9);
}

TEST(Restitution, RequestedRestitutionIsMeasured) {
  // Requested e via Material::restitution; measured within 2% (integration error at 1000 steps per contact
  // is ~1e-4; the remaining margin covers the map's own tolerance).
  for (double e : {0.3, 0.5, 0.9}) {
    Material material = dampedMaterial();
    material.restitution = e;
    const double wall = measureRestitution(material, true, 1.0);
    const double pair = measureRestitution(material, false, 1.0);
    std::printf("  requested e = %.2f: wall %.5f, sphere-sphere %.5f\n", e, wall, pair);
    EXPECT_NEAR(wall / e, 1.0, 0.02) << "sphere-wall, requested e = " << e;
    EXPECT_NEAR(pair / e, 1.0, 0.02) << "sphere-sphere, requested e = " << e;
  }
}

TEST(Restitution, PaperDampingIndependentOfSpeed) {
  // c_n = 0.3 given directly: e must be the same at 0.1, 1 and 5 m/s (within 1% of their mean: the law's
  // scale invariance is exact, so only integration error, ~1e-4, separates them) and equal
  // restitutionFromDamping(0.3) within 2%.
  const Material material = dampedMaterial();
  const double expected = restitutionFromDamping(0.3);
  for (bool wall : {true, false}) {
    double e[3];
    const double speeds[3] = {0.1, 1.0, 5.0};
    for (int i = 0; i < 3; ++i) e[i] = measureRestitution(material, wall, speeds[i]);
    const double mean = (e[0] + e[1] + e[2]) / 3;
    std::printf("  %s c_n = 0.3: e(0.1) %.5f  e(1) %.5f  e(5) %.5f  restitutionFromDamping %.5f\n",
                wall ? "wall  " : "sphere", e[0], e[1], e[2], expected);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(e[i] / mean, 1.0, 0.01) << (wall ? "wall" : "sphere-sphere") << ", v = " << speeds[i];
      EXPECT_NEAR(e[i] / expected, 1.0, 0.02) << (wall ? "wall" : "sphere-sphere") << ", v = " << speeds[i];
    }
  }
}

}  // namespace
}  // namespace cubepack
