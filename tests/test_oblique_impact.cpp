// Oblique impact of a sphere on a wall (docs/physics.md §2, tangential terms).
//
// Gross sliding: when the contact point slides throughout, rigid-body Coulomb impact theory gives, for a solid
// sphere (I = 2/5 m R^2) with normal impulse J_n = m (1 + e) v_n,
//   dv_t = -mu (1 + e) v_n,   d(omega) = (5/2) mu (1 + e) v_n / R,
// the spin turning the sphere towards rolling. By default the engine caps sliding friction at mu |F_cn|, the
// Hertz part of the normal force (the paper's form, docs/physics.md §2); then the friction impulse is mu J_cn,
// J_cn = int F_cn dt while the contact presses (1.370 m v_n for e = 0.5 instead of 1.5 m v_n). With CoulombLimit::Total the cap is mu times
// the total normal force and the theory above holds with damping too. Without damping the two agree.
//
// Sticking: at a fixed overlap, the initial tangential stiffness dF_t/d(delta_t) equals Mindlin's 8 G* a.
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
// Stiff enough that delta_max/R = 0.35% at v_n = 0.2 m/s: the lever arm of the friction torque (R or R - delta,
// whichever the engine uses) then differs from R by < 0.4%, well inside the 2% tolerance.
constexpr double kYoungs = 1e9;     // (Pa)
constexpr double kMu = 0.3;          // sliding friction (-)

/// Elastic impulse int x^(3/2) d(tau) of the scaled collision x'' = -x^(3/2) - 3 c x^(1/4) x' (in units of
/// m v_n), and its restitution, by RK4 (as in test_restitution.cpp).
void scaledCollision(double c_n, double& elastic_impulse, double& restitution) {
  const double h = 2e-4;
  auto accel = [c_n](double x, double v) {
    const double xp = std::max(x, 0.0);
    return -std::max(std::pow(xp, 1.5) + 3.0 * c_n * std::pow(xp, 0.25) * v, 0.0);
  };
  // Friction acts while the contact presses (total normal force > 0): once the total force is clamped at zero
  // near the end of the contact there is no normal load, so no friction, although the overlap lasts.
  auto elastic = [&](double x, double v) { return accel(x, v) < 0 ? std::pow(std::max(x, 0.0), 1.5) : 0.0; };
  double x = 0, v = 1, t = 0, J = 0;
  while (true) {
    const double x0 = x, v0 = v;
    const double k1x = v, k1v = accel(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = accel(x + h * k3x, v + h * k3v);
    const double x1 = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    x = x1;
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    J += 0.5 * h * (elastic(x0, v0) + elastic(x, v));
    t += h;
    // Run on to x = 0, past the clamp, where the sphere moves off force-free.
    if (t > 10 * h && x <= 0) break;
  }
  elastic_impulse = J;
  restitution = -v;
}

Material wallMaterial(bool elastic) {
  Material m;
  m.density = kDensity;
  m.youngs_modulus = kYoungs;
  m.poisson_ratio = 0.29;
  m.sliding_friction = kMu;
  m.rolling_friction = 0.0;
  m.damping_normal = 0.0;
  m.damping_tangential = 0.0;
  m.restitution.reset();
  if (!elastic) m.restitution = 0.5;
  return m;
}

struct Rebound {
  Vec3 velocity;
  Vec3 omega;
  double m = 0;
};

/// Sphere hits the floor z = 0 moving (+v_t, 0, -v_n), no spin; returns the state once it has left.
Rebound runOblique(const Material& material, double v_n, double v_t, CoulombLimit limit = CoulombLimit::Elastic) {
  const ShapeTemplate sphere = test_support::solidSphere(kRadius, kDensity);
  const PairParameters pp = pairParameters(material, material);
  const double delta_max = std::pow(15.0 * sphere.mass * v_n * v_n / (16.0 * pp.E_star * std::sqrt(kRadius)), 0.4);
  const double t_c = 2.943275 * delta_max / v_n;  // elastic contact time (s)

  // 2000 steps per contact: the Coulomb impulse is sampled to < 1e-3.
  SimulationSettings settings = test_support::tinySettings(material, t_c / 2000);
  settings.coulomb_limit = limit;
  test_support::TinyWorld sim(settings, sphere);
  sim.addFloor();
  sim.addFloorImpact(kRadius, Vec3(v_t, 0, -v_n));
  EXPECT_TRUE(sim.runThroughImpact(8000)) << "the impact did not finish";
  return {sim.velocity(0), sim.angularVelocity(0), sim.bodyMass(0)};
}

TEST(ObliqueImpact, GrossSlidingElastic) {
  // v_t/v_n = 3 with mu = 0.3, e = 1 (no damping, so both caps agree): the contact point's tangential speed drops by (7/2) mu (1+e) v_n =
  // 2.1 v_n < 3 v_n, so it slides throughout. Tolerance 2% on dv_t and on the spin (discretisation < 1e-3,
  // lever arm < 0.4%, the short micro-slip phase at first touch, where delta_t grows at 3 v_n against
  // delta_t,max at 0.36 v_n, < 0.1%).
  const double v_n = 0.2, v_t = 0.6, e = 1.0;
  const Rebound r = runOblique(wallMaterial(true), v_n, v_t);
  const double dv_t = r.velocity.x() - v_t;
  const double dv_t_expected = -kMu * (1 + e) * v_n;
  const double omega_expected = 2.5 * kMu * (1 + e) * v_n / kRadius;  // about +y: rolling direction for +x
  std::printf("  e = 1: v_n' %.6f (ref %.6f)  dv_t %.6f (ref %.6f)  omega_y %.4f (ref %.4f)\n", r.velocity.z(),
              e * v_n, dv_t, dv_t_expected, r.omega.y(), omega_expected);
  EXPECT_NEAR(r.velocity.z() / (e * v_n), 1.0, 0.005);  // elastic normal rebound (as test_hertz_impact.cpp)
  EXPECT_NEAR(dv_t / dv_t_expected, 1.0, 0.02);
  EXPECT_NEAR(r.omega.y() / omega_expected, 1.0, 0.02);
  EXPECT_NEAR((v_t + dv_t_expected) / r.velocity.x(), 1.0, 0.02);  // rebound tangential velocity itself
  // No motion out of the plane of incidence.
  EXPECT_NEAR(r.velocity.y(), 0.0, 1e-9);
  EXPECT_NEAR(r.omega.x(), 0.0, 1e-6);
  EXPECT_NEAR(r.omega.z(), 0.0, 1e-6);
  // Still sliding at the end: contact-point speed v_t' - omega R > 0.
  EXPECT_GT(r.velocity.x() - r.omega.y() * kRadius, 0.0);
}

TEST(ObliqueImpact, GrossSlidingDamped) {
  // Requested e = 0.5: v_t/v_n = 3 > (7/2) mu (1 + e) = 1.575, so sliding throughout. The normal rebound
  // matches e within 2% (as test_restitution.cpp). With the Coulomb limit on the total normal force
  // (CoulombLimit::Total), dv_t and the spin follow rigid-body Coulomb theory within 2%, as in the elastic
  // case; with the paper's limit mu |F_cn| (the default) the tangential impulse is mu times the Hertz part
  // of the normal impulse, J_cn from the scaled collision.
  const double v_n = 0.2, v_t = 0.6, e = 0.5;
  const Material material = wallMaterial(false);
  const PairParameters pp = pairParameters(material, material);
  double J_cn = 0, e_ref = 0;
  scaledCollision(pp.c_n, J_cn, e_ref);
  const Rebound paper = runOblique(material, v_n, v_t, CoulombLimit::Elastic);
  std::printf("  e = 0.5, limit mu |F_cn|: dv_t %.6f (ref %.6f)\n", paper.velocity.x() - v_t, -kMu * J_cn * v_n);
  EXPECT_NEAR((paper.velocity.x() - v_t) / (-kMu * J_cn * v_n), 1.0, 0.02);
  EXPECT_NEAR(paper.omega.y() / (2.5 * kMu * J_cn * v_n / kRadius), 1.0, 0.02);

  const Rebound r = runOblique(material, v_n, v_t, CoulombLimit::Total);
  const double dv_t = r.velocity.x() - v_t;
  const double dv_t_expected = -kMu * (1 + e) * v_n;
  const double omega_expected = 2.5 * kMu * (1 + e) * v_n / kRadius;
  std::printf("  e = 0.5 (c_n = %.5f): v_n'/v_n %.5f  dv_t %.6f (ref %.6f; a cap at mu |F_cn| would give %.6f)  "
              "omega_y %.4f (ref %.4f)\n",
              pp.c_n, r.velocity.z() / v_n, dv_t, dv_t_expected, -kMu * J_cn * v_n, r.omega.y(), omega_expected);
  EXPECT_NEAR(r.velocity.z() / (e * v_n), 1.0, 0.02);
  EXPECT_NEAR(dv_t / dv_t_expected, 1.0, 0.02);
  EXPECT_NEAR(r.omega.y() / omega_expected, 1.0, 0.02);
  EXPECT_GT(r.velocity.x() - r.omega.y() * kRadius, 0.0);
}

TEST(ObliqueImpact, MindlinInitialStiffness) {
  // At a fixed overlap, a tangential displacement increment of 1e-6 delta_t,max: the secant stiffness then
  // equals the initial tangent stiffness to 1e-6, and must equal 8 G* a, a = sqrt(Rbar delta_n), within 1%.
  // No damping (c_t = 0), so the tangential force is the elastic Mindlin-Deresiewicz term alone.
  for (double sigma : {0.29, 0.4}) {
    Material material = wallMaterial(true);
    material.poisson_ratio = sigma;
    const PairParameters pp = pairParameters(material, material);
    const double G = material.youngs_modulus / (2 * (1 + sigma));
    const double G_star = 1.0 / ((2 - sigma) / G + (2 - sigma) / G);
    EXPECT_NEAR(pp.G_star / G_star, 1.0, 1e-12);

    ContactKinematics k;
    k.normal = Vec3(0, 0, -1);  // i above a wall
    k.overlap = 2e-6;
    k.R_bar = kRadius;
    k.m_bar = 1e-3;
    k.w_rel = Vec3::Zero();
    const double delta_t_max = kMu * (2 - sigma) / (2 * (1 - sigma)) * k.overlap;
    const double increment = 1e-6 * delta_t_max;
    const double dt = 1e-6;
    k.v_rel = Vec3(increment / dt, 0, 0);  // j (the wall) moves +x relative to i, tangentially
    Vec3 history = Vec3::Zero();
    const ContactForce f = evaluateContact(k, pp, dt, history);
    const Vec3 f_t = f.force - f.force.dot(k.normal) * k.normal;
    const double a = std::sqrt(k.R_bar * k.overlap);
    const double stiffness = f_t.norm() / increment;
    std::printf("  sigma = %.2f: dF_t/d(delta_t) %.6e, 8 G* a %.6e, |history| %.3e (increment %.3e)\n", sigma,
                stiffness, 8 * G_star * a, history.norm(), increment);
    EXPECT_NEAR(stiffness / (8 * G_star * a), 1.0, 0.01) << "sigma = " << sigma;
    EXPECT_NEAR(history.norm() / increment, 1.0, 1e-9) << "history must advance by v_t dt";
    // The friction drags i along with j: force on i along +x.
    EXPECT_GT(f_t.x(), 0.0);
    EXPECT_FALSE(f.sliding);
  }
}

TEST(ObliqueImpact, MindlinInitialStiffnessUnlikeMaterials) {
  // Particle on a wall of another material: the initial stiffness is still Mindlin's 8 G* a with
  // 1/G* = (2 - s_i)/G_i + (2 - s_j)/G_j (1%, as above).
  Material particle = wallMaterial(true), wall = wallMaterial(true);
  particle.poisson_ratio = 0.25;
  wall.youngs_modulus = 4 * kYoungs;
  wall.poisson_ratio = 0.35;
  const PairParameters pp = pairParameters(particle, wall);
  const double G_i = particle.youngs_modulus / (2 * (1 + particle.poisson_ratio));
  const double G_j = wall.youngs_modulus / (2 * (1 + wall.poisson_ratio));
  const double G_star = 1.0 / ((2 - particle.poisson_ratio) / G_i + (2 - wall.poisson_ratio) / G_j);
  EXPECT_NEAR(pp.G_star / G_star, 1.0, 1e-12);
  ContactKinematics k;
  k.normal = Vec3(0, 0, -1);
  k.overlap = 2e-6;
  k.R_bar = kRadius;
  k.m_bar = 1e-3;
  k.w_rel = Vec3::Zero();
  const double increment = 1e-13;  // < 1e-6 of any delta_t,max here (~7e-7 m)
  const double dt = 1e-6;
  k.v_rel = Vec3(0, increment / dt, 0);
  Vec3 history = Vec3::Zero();
  const ContactForce f = evaluateContact(k, pp, dt, history);
  const Vec3 f_t = f.force - f.force.dot(k.normal) * k.normal;
  const double stiffness = f_t.norm() / increment;
  const double a = std::sqrt(k.R_bar * k.overlap);
  std::printf("  unlike materials: dF_t/d(delta_t) %.6e, 8 G* a %.6e\n", stiffness, 8 * G_star * a);
  EXPECT_NEAR(stiffness / (8 * G_star * a), 1.0, 0.01);
}

TEST(ObliqueImpact, CoulombLimit) {
  // Past delta_t,max the tangential force is mu |F_cn| (exactly) and the contact reports sliding.
  const Material material = wallMaterial(true);
  const PairParameters pp = pairParameters(material, material);
  ContactKinematics k;
  k.normal = Vec3(0, 0, -1);
  k.overlap = 2e-6;
  k.R_bar = kRadius;
  k.m_bar = 1e-3;
  k.w_rel = Vec3::Zero();
  const double dt = 1e-6;
  k.v_rel = Vec3(1.0, 0, 0);  // 1e-6 m per step, far past delta_t,max = 7e-7 m
  Vec3 history = Vec3::Zero();
  const ContactForce f = evaluateContact(k, pp, dt, history);
  const Vec3 f_t = f.force - f.force.dot(k.normal) * k.normal;
  EXPECT_NEAR(f_t.norm() / (kMu * hertzForce(pp.E_star, k.R_bar, k.overlap)), 1.0, 1e-9);
  EXPECT_TRUE(f.sliding);
  const double delta_t_max = kMu * (2 - 0.29) / (2 * (1 - 0.29)) * k.overlap;
  EXPECT_NEAR(history.norm() / delta_t_max, 1.0, 1e-9) << "history is capped at delta_t,max";
}

}  // namespace
}  // namespace cubepack
