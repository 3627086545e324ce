// Elastic Hertz impact (docs/physics.md §2, normal elastic term) against its closed form: sphere-sphere head-on
// and sphere-wall, no damping (e = 1), at two impact speeds and two time steps.
//
// With F = K delta^(3/2), K = (4/3) E* sqrt(Rbar), and reduced mass mbar, energy conservation gives
//   delta_max = (15 mbar v^2 / (16 E* sqrt(Rbar)))^(2/5),   F_max = K delta_max^(3/2),
// and the contact lasts t_c = 2 * int_0^1 dx / sqrt(1 - x^(5/2)) * delta_max / v = 2.943275... delta_max / v.
// The rebound speed equals the impact speed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "cubepack/contact_model.hpp"
#include "cubepack/material.hpp"
#include "cubepack/shape.hpp"
#include "cubepack/simulation.hpp"

#include "support/tiny_world.hpp"

namespace cubepack {
namespace {

constexpr double kRadius = 0.005;      // sphere radius R (m)
constexpr double kDensity = 2500.0;    // (kg/m^3)
constexpr double kYoungs = 1e8;        // E (Pa): stiff enough that delta_max/R stays a few per cent at 1 m/s
constexpr double kPoisson = 0.29;      // (-)

/// 2 * int_0^1 dx / sqrt(1 - x^(5/2)), computed here rather than typed in. With x = 1 - u^2 the integrand
/// 4u / sqrt(1 - (1 - u^2)^(5/2)) is smooth on [0, 1] (it tends to 4/sqrt(5/2) as u -> 0), so composite
/// Simpson with 20000 panels is exact to far better than 1e-9.
double hertzDurationConstant() {
  auto g = [](double u) {
    if (u < 1e-8) return 4.0 / std::sqrt(2.5);
    const double x = 1.0 - u * u;
    return 4.0 * u / std::sqrt(1.0 - std::pow(x, 2.5));
  };
  const int n = 20000;
  const double h = 1.0 / n;
  double sum = g(0.0) + g(1.0);
  for (int k = 1; k < n; ++k) sum += (k % 2 ? 4.0 : 2.0) * g(k * h);
  return sum * h / 3.0;
}

Material elasticMaterial() {
  Material m;
  m.density = kDensity;
  m.youngs_modulus = kYoungs;
  m.poisson_ratio = kPoisson;
  m.sliding_friction = 0.3;  // no tangential motion in a head-on impact: friction plays no part
  m.rolling_friction = 0.0;
  m.damping_normal = 0.0;
  m.damping_tangential = 0.0;
  m.restitution.reset();
  return m;
}

struct HertzPrediction {
  double delta_max = 0;  // (m)
  double force_max = 0;  // (N)
  double duration = 0;   // (s)
};

HertzPrediction predict(double E_star, double R_bar, double m_bar, double v) {
  HertzPrediction p;
  p.delta_max = std::pow(15.0 * m_bar * v * v / (16.0 * E_star * std::sqrt(R_bar)), 0.4);
  p.force_max = hertzForce(E_star, R_bar, p.delta_max);
  p.duration = hertzDurationConstant() * p.delta_max / v;
  return p;
}

struct ImpactMeasurement {
  double delta_max = 0;
  double force_max = 0;
  double duration = 0;
  double rebound_speed = 0;
  long contact_steps = 0;
};

/// Run one head-on impact and measure it by sampling every step. The overlap comes from the body positions
/// (independent of the engine's contact records); the entry and exit times are located by linear
/// interpolation of the overlap between the samples either side of zero. Near zero overlap the motion is
/// almost uniform (the Hertz force grows as t^(3/2)), so that interpolation is exact to O(dt^2).
ImpactMeasurement runImpact(bool wall, double v, int steps_per_contact, const Material& wall_material = elasticMaterial()) {
  const Material material = elasticMaterial();
  const ShapeTemplate sphere = test_support::solidSphere(kRadius, kDensity);
  const double m = sphere.mass;

  const PairParameters pp = pairParameters(material, wall ? wall_material : material);
  const double R_bar = wall ? kRadius : kRadius / 2;
  const double m_bar = wall ? m : m / 2;
  const HertzPrediction ref = predict(pp.E_star, R_bar, m_bar, v);

  SimulationSettings settings = test_support::tinySettings(material, ref.duration / steps_per_contact);
  settings.wall_material = wall_material;

  test_support::TinyWorld sim(settings, sphere);
  sim.addHeadOnImpact(wall, kRadius, v);

  ImpactMeasurement out;
  double prev = sim.impactOverlap();
  double prev_t = sim.time();
  bool in_contact = false, done = false;
  double t_in = 0, t_out = 0;
  const long max_steps = 3L * steps_per_contact + 200;
  long after = 0;
  for (long k = 0; k < max_steps && after < 20; ++k) {
    sim.step();
    const double d = sim.impactOverlap();
    const double t = sim.time();
    if (!in_contact && !done && d > 0) {
      in_contact = true;
      t_in = prev_t + (t - prev_t) * (0 - prev) / (d - prev);
    }
    if (in_contact) {
      ++out.contact_steps;
      out.delta_max = std::max(out.delta_max, d);
      out.force_max = std::max(out.force_max, sim.contactForce(0).norm());
      if (d <= 0) {
        in_contact = false;
        done = true;
        t_out = prev_t + (t - prev_t) * (0 - prev) / (d - prev);
      }
    }
    if (done) ++after;
    prev = d;
    prev_t = t;
  }
  EXPECT_TRUE(done) << "the impact did not end within " << max_steps << " steps";
  out.duration = t_out - t_in;
  out.rebound_speed = sim.separationSpeed();

  // 1% on delta_max, F_max and t_c: sampled every step with >= 500 steps per contact, the sampling error of
  // the maximum is ~(pi/N)^2/8 < 1e-5 and velocity Verlet's error O((pi/N)^2) < 4e-5, so 1% leaves room only
  // for a wrong law (a factor in E*, Rbar or mbar moves these by >= 10%).
  std::printf("  %s v=%.2f N=%d: delta_max %.6e (ref %.6e)  F_max %.6e (ref %.6e)  t_c %.6e (ref %.6e)  "
              "rebound %.6f\n",
              wall ? "wall  " : "sphere", v, steps_per_contact, out.delta_max, ref.delta_max, out.force_max,
              ref.force_max, out.duration, ref.duration, out.rebound_speed / v);
  EXPECT_NEAR(out.delta_max / ref.delta_max, 1.0, 0.01);
  EXPECT_NEAR(out.force_max / ref.force_max, 1.0, 0.01);
  EXPECT_NEAR(out.duration / ref.duration, 1.0, 0.01);
  // 0.5% on the rebound: without damping the only loss is integration error, O(1e-4) at these steps.
  EXPECT_NEAR(out.rebound_speed / v, 1.0, 0.005);
  EXPECT_GE(out.contact_steps, 200) << "contact not resolved";
  return out;
}

TEST(HertzImpact, DurationConstant) {
  // Reference value of 2 * int_0^1 dx/sqrt(1 - x^(5/2)) = 2 sqrt(pi) Gamma(7/5)/Gamma(9/10); Gamma evaluated
  // by the standard library, so this is an independent closed form of the same number (to 1e-6).
  const double closed = 2.0 * std::sqrt(kPi) * std::tgamma(1.4) / std::tgamma(0.9);
  EXPECT_NEAR(hertzDurationConstant(), closed, 1e-6);
  // = 2.943275. (The familiar 2.87 is the constant of the same duration written as
  // 2.87 (mbar^2 / (Rbar E*^2 v))^(1/5): 2.943275 * (15/16)^(2/5) = 2.868.)
  EXPECT_NEAR(hertzDurationConstant(), 2.943275, 1e-6);
}

TEST(HertzImpact, SphereWall) {
  for (double v : {0.1, 1.0})
    for (int n : {500, 2000}) {
      SCOPED_TRACE(testing::Message() << "v = " << v << " m/s, " << n << " steps per contact");
      runImpact(true, v, n);
    }
}

TEST(HertzImpact, SphereSphere) {
  for (double v : {0.1, 1.0})
    for (int n : {500, 2000}) {
      SCOPED_TRACE(testing::Message() << "v = " << v << " m/s, " << n << " steps per contact");
      runImpact(false, v, n);
    }
}

TEST(HertzImpact, SphereOnWallOfOtherMaterial) {
  // The wall's own E and sigma enter E* (1/E* = (1 - s_i^2)/E_i + (1 - s_w^2)/E_w): a wall five times stiffer
  // with sigma = 0.2 changes delta_max by 18%, so the 1% tolerances tell the wall's material from the
  // particle's.
  Material wall = elasticMaterial();
  wall.youngs_modulus = 5 * kYoungs;
  wall.poisson_ratio = 0.2;
  runImpact(true, 1.0, 1000, wall);
}

TEST(HertzImpact, MaxForceEqualsContactLaw) {
  // The elastic force of the contact law at a given overlap, through the public function, against the
  // Hertz closed form (4/3) E* sqrt(Rbar) delta^(3/2) with E* from the two materials (exact to rounding).
  Material a = elasticMaterial(), b = elasticMaterial();
  b.youngs_modulus = 3e8;
  b.poisson_ratio = 0.2;
  const PairParameters pp = pairParameters(a, b);
  const double E_star = 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                               (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
  EXPECT_NEAR(pp.E_star / E_star, 1.0, 1e-12);
  ContactKinematics k;
  k.normal = Vec3::UnitZ();
  k.overlap = 1e-5;
  k.R_bar = 0.0025;
  k.m_bar = 1e-3;
  k.v_rel = Vec3::Zero();
  k.w_rel = Vec3::Zero();
  Vec3 history = Vec3::Zero();
  const ContactForce f = evaluateContact(k, pp, 1e-6, history);
  const double expected = (4.0 / 3.0) * E_star * std::sqrt(k.R_bar) * std::pow(k.overlap, 1.5);
  EXPECT_NEAR(f.normal_elastic / expected, 1.0, 1e-12);
  // The force on i points away from j: along -normal.
  EXPECT_NEAR(f.force.dot(-k.normal) / expected, 1.0, 1e-12);
}

}  // namespace
}  // namespace cubepack
