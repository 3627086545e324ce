// Resting contacts of cubes (docs/physics.md §1-2 with the default material): a cube dropped at a random tilt comes
// to rest on a face, and an aligned column of five cubes on a floor stands still.
#include <gtest/gtest.h>

#include <algorithm>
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

constexpr double kEdge = 0.01;  // cube edge a (m)
constexpr double kG = 9.81;     // (m/s^2)

ShapeTemplate defaultCube() {
  return test_support::cube(kEdge, Material{}.density, MassModel::Union);  // n = 4, r = a/6
}

SimulationSettings defaultSettings() {
  // The default material E = 1e7 Pa, c_n = c_t = 0.3, mu_s = 0.3, mu_r = 0.002; time step 1e-5 s.
  return test_support::tinySettings(Material{}, 1e-5, Vec3(0, 0, -kG));
}

/// cos of the angle between z and the body axis nearest to it. The cube's faces are normal to its shape-frame
/// axes, and orientation() maps the shape frame to the world.
double nearestAxisCos(const Quat& q) {
  const Mat3 R = q.toRotationMatrix();
  return R.row(2).cwiseAbs().maxCoeff();  // |z . u_k| for the three axes u_k = R e_k
}

/// A rotation uniform on SO(3) (Shoemake's method).
Quat randomOrientation(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  const double u1 = u(rng), u2 = 2 * kPi * u(rng), u3 = 2 * kPi * u(rng);
  return Quat(std::sqrt(u1) * std::cos(u3), std::sqrt(1 - u1) * std::sin(u2), std::sqrt(1 - u1) * std::cos(u2),
              std::sqrt(u1) * std::sin(u3));
}

TEST(Resting, DroppedCubeSettlesOnAFace) {
  // Three drops from 3 cm (centre height) at random orientations, each run for 1 s of simulated time.
  // At rest: the nearest body axis within 2 degrees of z (a cube tilted on an edge or a vertex is not at
  // rest: its weight has a lever arm); the centre at a/2 within 2% (static overlaps are ~3 um = 0.06%);
  // kinetic energy below 1e-6 m g a, i.e. speeds below ~1.4 mm/s, against 0.77 m/s at impact.
  const ShapeTemplate cube = defaultCube();
  std::mt19937_64 rng(20240601);
  for (int drop = 0; drop < 3; ++drop) {
    test_support::TinyWorld sim(defaultSettings(), cube);
    sim.addFloor();
    sim.add({.position = Vec3(0, 0, 0.03), .orientation = randomOrientation(rng)});
    sim.runFor(1.0);
    const double m = sim.bodyMass(0);
    const double tilt_deg = std::acos(std::min(1.0, nearestAxisCos(sim.orientation(0)))) * 180 / kPi;
    const double height = sim.position(0).z();
    const double ke = sim.kineticEnergy();
    std::printf("  drop %d: tilt %.4f deg, height/(a/2) %.5f, KE/(m g a) %.2e, largest overlap %.2e m\n", drop,
                tilt_deg, height / (kEdge / 2), ke / (m * kG * kEdge), sim.stats().max_overlap);
    EXPECT_LT(tilt_deg, 2.0) << "drop " << drop;
    EXPECT_NEAR(height / (kEdge / 2), 1.0, 0.02) << "drop " << drop;
    EXPECT_LT(ke, 1e-6 * m * kG * kEdge) << "drop " << drop;
    // The largest overlap is printed, not bounded: with the soft default E a corner impact at 0.77 m/s
    // overlaps by Hertz's (15 m v^2 / (16 E* sqrt(r)))^(2/5) ~ 0.4 mm = 4% of a, above the 1% docs/physics.md aims
    // at for gentle pours.
  }
}

TEST(Resting, ColumnOfFiveCubesStandsStill) {
  // Five cubes, each started at rest 1 um above its contact position, so that they fall into place by less
  // than the static overlaps (~3-9 um) and the column is loaded without an impact. A perfectly aligned column
  // would stay put by symmetry alone, so each cube is offset horizontally by up to 0.2% of a and turned by up
  // to 0.2 degrees about a random axis. After 0.5 s every cube's horizontal drift from its start is below 1%
  // of a and the column has not toppled: axes within 1 degree of z, heights each within 1% of (k + 1/2) a.
  const ShapeTemplate cube = defaultCube();
  test_support::TinyWorld sim(defaultSettings(), cube);
  sim.addFloor();
  const int n = 5;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec3> start;
  for (int k = 0; k < n; ++k) {
    test_support::Start b;
    b.position = Vec3(0.002 * kEdge * u(rng), 0.002 * kEdge * u(rng), (k + 0.5) * kEdge + (k + 1) * 1e-6);
    const Vec3 axis = Vec3(u(rng), u(rng), u(rng)).normalized();
    b.orientation = Quat(Eigen::AngleAxisd(0.2 * kPi / 180 * std::abs(u(rng)), axis));
    start.push_back(b.position);
    sim.add(b);
  }
  double worst_drift = 0, worst_tilt = 0;
  sim.runFor(0.5, 1000, [&] {  // checked every 0.01 s
    for (int k = 0; k < n; ++k) {
      const Vec3 dx = sim.position(k) - start[k];
      const double drift = std::hypot(dx.x(), dx.y());
      const double tilt = std::acos(std::min(1.0, nearestAxisCos(sim.orientation(k)))) * 180 / kPi;
      worst_drift = std::max(worst_drift, drift);
      worst_tilt = std::max(worst_tilt, tilt);
    }
  });
  for (int k = 0; k < n; ++k) {
    const Vec3 x = sim.position(k);
    const Vec3 dx = x - start[k];
    EXPECT_LT(std::hypot(dx.x(), dx.y()), 0.01 * kEdge) << "cube " << k;
    EXPECT_LT(std::acos(std::min(1.0, nearestAxisCos(sim.orientation(k)))) * 180 / kPi, 1.0) << "cube " << k;
    EXPECT_NEAR(x.z() / ((k + 0.5) * kEdge), 1.0, 0.01) << "cube " << k;
  }
  EXPECT_LT(worst_drift, 0.01 * kEdge);
  EXPECT_LT(worst_tilt, 1.0);
  std::printf("  column: largest horizontal drift %.3e a, largest tilt %.3e deg, KE %.3e J, top height %.6f m\n",
              worst_drift / kEdge, worst_tilt, sim.kineticEnergy(), sim.position(n - 1).z());
}

}  // namespace
}  // namespace cubepack
