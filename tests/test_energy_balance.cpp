// Energy never increases without input (docs/physics.md §2-3): a bed of spheres bouncing in a box of plane walls
// with normal damping and rolling friction. The total energy is kinetic + gravitational + the elastic energy
// stored in the Hertz contacts, (2/5) F_cn delta = (8/15) E* sqrt(Rbar) delta^(5/2) per contact: without that
// last term kinetic + potential energy rises every time a contact unloads.
//
// Sliding friction is off: the Mindlin-Deresiewicz spring stores energy too, but under a varying normal load it
// is not a conservative spring (its stored energy is not a function of the state), so "never increases" is not
// a theorem of the law with it. The dashpot, the Coulomb cap and the constant rolling torque only dissipate.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "cubepack/material.hpp"
#include "cubepack/shape.hpp"
#include "cubepack/simulation.hpp"

#include "support/tiny_world.hpp"

namespace cubepack {
namespace {

constexpr double kRadius = 0.005;  // (m)
constexpr double kHalfWidth = 0.03;  // box half width (m): 6 radii

double elasticEnergy(const Simulation& sim) {
  const PairParameters pp_body = pairParameters(sim.settings().material, sim.settings().material);
  const PairParameters pp_wall = pairParameters(sim.settings().material, sim.settings().wall_material);
  double e = 0;
  for (const ContactRecord& c : sim.contacts()) {
    const bool wall = c.body_j < 0;
    const double R_bar = wall ? kRadius : kRadius / 2;
    const double E_star = wall ? pp_wall.E_star : pp_body.E_star;
    e += 8.0 / 15.0 * E_star * std::sqrt(R_bar) * std::pow(c.overlap, 2.5);
  }
  return e;
}

struct BedRecord {
  double worst_rise = 0;     // largest rise of the total energy between records, over the initial energy
  double worst_change = 0;   // largest |E - E(0)| over the initial energy
  double dissipated = 0;     // (E(0) - E(end)) over the initial energy
  double max_elastic = 0;    // largest elastic share of the initial energy seen
  long records = 0;
};

/// 20 spheres dropped into a box of five plane walls, run for 0.3 s with a record every 50 steps.
BedRecord runBed(const Material& material) {
  // Sphere-sphere contact at the largest speed (~1.3 m/s after falling) lasts ~1e-3 s: 2e-6 s gives ~500
  // steps per contact.
  test_support::TinyWorld sim(test_support::tinySettings(material, 2e-6, Vec3(0, 0, -9.81)),
                              test_support::solidSphere(kRadius, material.density));
  sim.addFloor();
  sim.addWall(PlaneWall{Vec3(-kHalfWidth, 0, 0), Vec3(1, 0, 0), {}});
  sim.addWall(PlaneWall{Vec3(kHalfWidth, 0, 0), Vec3(-1, 0, 0), {}});
  sim.addWall(PlaneWall{Vec3(0, -kHalfWidth, 0), Vec3(0, 1, 0), {}});
  sim.addWall(PlaneWall{Vec3(0, kHalfWidth, 0), Vec3(0, -1, 0), {}});

  // 20 spheres on a 4 x 5 grid of sites 2.4 R and 2.2 R apart at heights 1-5 cm, jittered, with random
  // velocities up to 0.5 m/s and spins up to 100 rad/s.
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 20; ++k) {
    test_support::Start b;
    const int ix = k % 4, iy = (k / 4) % 5;
    b.position = Vec3((ix - 1.5) * 2.4 * kRadius + 0.1 * kRadius * u(rng),
                      (iy - 2) * 2.2 * kRadius + 0.05 * kRadius * u(rng), 0.01 + 0.002 * k);
    b.velocity = Vec3(u(rng), u(rng), u(rng)) * 0.5 / std::sqrt(3.0);
    b.angular_velocity = Vec3(u(rng), u(rng), u(rng)) * 100 / std::sqrt(3.0);
    sim.add(b);
  }

  // Changes are measured against the initial kinetic + potential energy (potential m g z from the floor).
  const double scale = sim.kineticEnergy() + sim.potentialEnergy();
  const double start = sim.kineticEnergy() + sim.potentialEnergy() + elasticEnergy(sim);
  double previous = start;
  BedRecord r;
  sim.runFor(0.3, 50, [&] {
    const double elastic = elasticEnergy(sim);
    const double now = sim.kineticEnergy() + sim.potentialEnergy() + elastic;
    r.worst_rise = std::max(r.worst_rise, (now - previous) / scale);
    r.worst_change = std::max(r.worst_change, std::abs(now - start) / scale);
    r.max_elastic = std::max(r.max_elastic, elastic / scale);
    previous = now;
    ++r.records;
  });
  r.dissipated = (start - previous) / scale;
  return r;
}

TEST(EnergyBalance, DampedBedNeverGainsEnergy) {
  Material material;  // default E = 1e7 Pa, c_n = 0.3
  material.sliding_friction = 0.0;
  material.rolling_friction = 0.002;
  material.restitution.reset();
  const BedRecord r = runBed(material);
  std::printf("  damped: %ld records, largest rise between records %.3e of the initial energy; dissipated %.3f; "
              "largest elastic share %.3e\n",
              r.records, r.worst_rise, r.dissipated, r.max_elastic);
  // Velocity Verlet's energy error oscillates with amplitude ~(pi/N)^2/8 ~ 5e-6 of a contact's energy for
  // N = 500 steps per contact, and the contacts hold at most a fraction of the total: 1e-5 of the initial
  // energy bounds the numerical rise; a missing dissipation sign or a wrong clamp gives far more.
  EXPECT_LT(r.worst_rise, 1e-5);
  EXPECT_GT(r.dissipated, 0.1) << "the bed should dissipate a fair share in 0.3 s";
  EXPECT_GT(r.max_elastic, 0.0) << "no contact was ever seen";
}

TEST(EnergyBalance, ElasticBedConservesEnergy) {
  // No damping, no friction of any kind: the same bed conserves its total energy to the integrator's
  // accuracy. Verlet's bounded error (~(pi/N)^2/8 = 5e-6 of the contact energy, N = 500, with contacts holding
  // at most ~12% of the total) and the error of each contact's entry between steps stay below 1e-5 of the
  // total; a force that is not the gradient of the Hertz energy (a wrong Rbar or E* for one kind of pair)
  // would drift by per cents.
  Material material;
  material.sliding_friction = 0.0;
  material.rolling_friction = 0.0;
  material.damping_normal = 0.0;
  material.damping_tangential = 0.0;
  material.restitution.reset();
  const BedRecord r = runBed(material);
  std::printf("  elastic: %ld records, largest |E - E(0)| %.3e of the initial energy; largest elastic share %.3e\n",
              r.records, r.worst_change, r.max_elastic);
  EXPECT_LT(r.worst_change, 1e-5);
  EXPECT_GT(r.max_elastic, 1e-3) << "the bed should be loading its contacts";
}

}  // namespace
}  // namespace cubepack
