// Damping sized per body pair (docs/physics.md §2, damping_scope): a cube that meets a wall or another cube
// face, edge or vertex first rebounds with the restitution its material asks for, whatever the number of
// element contacts it makes (16, 4 and 1 for 4 spheres per edge); with the damping sized per element contact
// the face-first one rebounds far less, as k contacts damp like c_n sqrt(k).
//
// Each impact is central (the contact lies on the line through the centres of mass), so no rotation is excited
// and every element contact of the impact has the same overlap throughout: the pair then follows the scaled
// equation of one contact of the pair's stiffness exactly, and its restitution is that of the material up to
// the integration error (1000 steps or more per contact: ~1e-4, test_restitution.cpp) and the map's own
// tolerance. 1% covers both and catches any error in the rule: a share of 1/k instead of sqrt(1/k) in the
// dashpots of a face (k = 16) moves e by far more.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include "cubepack/damping_from_restitution.hpp"
#include "cubepack/material.hpp"
#include "cubepack/simulation.hpp"

#include "support/tiny_world.hpp"

namespace cubepack {
namespace {

constexpr double kEdge = 0.01;       // a (m)
constexpr double kDensity = 2500.0;  // (kg/m^3)
constexpr double kSpeed = 0.5;       // approach speed (m/s)
constexpr double kRestitution = 0.5;

Material material(DampingScope scope) {
  Material m;
  m.density = kDensity;
  m.youngs_modulus = 1e8;  // the largest element overlap stays below 0.1 r at 0.5 m/s
  m.rolling_friction = 0;
  m.restitution = kRestitution;
  m.damping_scope = scope;
  return m;
}

enum class First { Face, Edge, Vertex };

// The cube's orientation for which it meets a plane below it (normal +z) with a face, an edge or a vertex.
Quat facing(First first) {
  switch (first) {
    case First::Face: return Quat::Identity();
    case First::Edge: return Quat(Eigen::AngleAxisd(kPi / 4, Vec3::UnitX()));
    case First::Vertex: return Quat::FromTwoVectors(Vec3(-1, -1, -1).normalized(), -Vec3::UnitZ());
  }
  return Quat::Identity();
}

const char* name(First first) { return first == First::Face ? "face" : first == First::Edge ? "edge" : "vertex"; }

// Time step: 1/2000 of the elastic contact time of a face, the shortest (its 16 contacts are the stiffest).
double timeStep(const ShapeTemplate& cube, double m_bar) {
  const PairParameters p = pairParameters(material(DampingScope::Element), material(DampingScope::Element));
  const double r = cube.radii[0], k = 16;
  const double delta_max = std::pow(15.0 * m_bar * kSpeed * kSpeed / (16.0 * k * p.E_star * std::sqrt(r)), 0.4);
  return 2.943275 * delta_max / kSpeed / 2000;
}

// Lowest z of the cube's element spheres relative to its centre, in orientation q.
double lowestSphere(const ShapeTemplate& cube, const Quat& q) {
  double low = 0;
  const Quat principal = q * cube.shape_to_principal.conjugate();  // the centres are in the principal frame
  for (std::size_t s = 0; s < cube.centres.size(); ++s)
    low = std::min(low, (principal * cube.centres[s]).z() - cube.radii[s]);
  return low;
}

// Step through one impact: until the bodies have touched and then been apart for 20 steps.
void runThroughImpact(test_support::TinyWorld& world) {
  bool touched = false;
  long apart = 0;
  EXPECT_TRUE(world.runUntil(
      [&] {
        touched |= !world.contacts().empty();
        if (touched && world.contacts().empty()) ++apart;
        return apart >= 20;
      },
      200000))
      << "the impact did not finish";
}

// A cube falling on a wall at kSpeed (no gravity): its rebound speed over kSpeed.
double onWall(DampingScope scope, First first) {
  const ShapeTemplate cube = test_support::cube(kEdge, kDensity, MassModel::Union);
  test_support::TinyWorld world(test_support::tinySettings(material(scope), timeStep(cube, cube.mass)), cube);
  world.addFloor();
  const Quat q = facing(first);
  const double gap = 20 * kSpeed * world.settings().time_step;
  world.add({.position = Vec3(0, 0, -lowestSphere(cube, q) + gap), .orientation = q, .velocity = Vec3(0, 0, -kSpeed)});
  runThroughImpact(world);
  EXPECT_LT(world.angularVelocity(0).norm() * kEdge, 1e-6 * kSpeed) << "the impact was not central";
  return world.velocity(0).z() / kSpeed;
}

// Two cubes closing at kSpeed along z, alike turned: they meet face to face, edge to edge or vertex to vertex,
// each element contact head-on. (A sphere landing between others, as an edge or a vertex does on a face, meets
// them along inclined normals, whose dashpots act on the pair's approach with c_n cos(theta): such a pair
// rebounds a little more than the material's e, under either scope, with theta fixed by the sphere lattice.)
double onCube(DampingScope scope, First first) {
  const ShapeTemplate cube = test_support::cube(kEdge, kDensity, MassModel::Union);
  test_support::TinyWorld world(test_support::tinySettings(material(scope), timeStep(cube, cube.mass / 2)), cube);
  const Quat q = facing(first);
  const double gap = 20 * kSpeed * world.settings().time_step;
  // The cube is centrally symmetric: the lower one's top lies as far above its centre as its bottom below.
  world.add({.position = Vec3(0, 0, lowestSphere(cube, q)), .orientation = q, .velocity = Vec3(0, 0, kSpeed / 2)});
  world.add({.position = Vec3(0, 0, -lowestSphere(cube, q) + gap), .orientation = q, .velocity = Vec3(0, 0, -kSpeed / 2)});
  runThroughImpact(world);
  return (world.velocity(1).z() - world.velocity(0).z()) / kSpeed;
}

TEST(PairDamping, CubeOnWallRestitutionIsTheMaterialsWhateverItMeetsItWith) {
  for (First first : {First::Face, First::Edge, First::Vertex}) {
    const double pair = onWall(DampingScope::Pair, first), element = onWall(DampingScope::Element, first);
    std::printf("  cube on wall, %s first: e = %.4f per pair, %.4f per element contact (material %.2f)\n",
                name(first), pair, element, kRestitution);
    EXPECT_NEAR(pair, kRestitution, 0.01 * kRestitution) << name(first) << " first";
  }
  // Per element contact a face's 16 contacts damp like c_n sqrt(16): e(4 c_n), far below the material's.
  const double face = onWall(DampingScope::Element, First::Face);
  EXPECT_NEAR(face, restitutionFromDamping(4 * dampingFromRestitution(kRestitution)), 0.01);
  EXPECT_LT(face, 0.5 * kRestitution);
  // One element contact is the same under either scope.
  EXPECT_NEAR(onWall(DampingScope::Element, First::Vertex), kRestitution, 0.01 * kRestitution);
}

TEST(PairDamping, CubeOnCubeRestitutionIsTheMaterialsWhateverItMeetsItWith) {
  for (First first : {First::Face, First::Edge, First::Vertex}) {
    const double pair = onCube(DampingScope::Pair, first);
    std::printf("  cube on cube, %s first: e = %.4f per pair\n", name(first), pair);
    EXPECT_NEAR(pair, kRestitution, 0.01 * kRestitution) << name(first) << " first";
  }
  EXPECT_LT(onCube(DampingScope::Element, First::Face), 0.5 * kRestitution);
}

// A bed of 150 jostling cubes (past 128 bodies the forces run on both threads) with the damping sized per pair,
// 2000 steps: the bit patterns of every pose and velocity at the end.
std::vector<std::uint64_t> pairScopeBed(int threads) {
  SimulationSettings settings = test_support::tinySettings(material(DampingScope::Pair), 1e-6, Vec3(0, 0, -9.81));
  settings.threads = threads;
  const ShapeTemplate cube = test_support::cube(kEdge, kDensity, MassModel::Union, 2);
  test_support::TinyWorld world(settings, cube);
  world.addFloor();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const double pitch = 1.01 * kEdge;  // gaps of 0.01 a, closed within a few hundred steps
  for (int layer = 0; layer < 6; ++layer)
    for (int row = 0; row < 5; ++row)
      for (int col = 0; col < 5; ++col)
        world.add({.position = Vec3((col - 2) * pitch, (row - 2) * pitch, 0.51 * kEdge + layer * pitch),
                   .velocity = Vec3(0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)),
                   .angular_velocity = Vec3(5 * u(rng), 5 * u(rng), 5 * u(rng))});
  world.run(2000);
  EXPECT_GT(world.contacts().size(), 150u);
  std::vector<std::uint64_t> out;
  const Simulation::DynamicState d = world.dynamicState();
  for (int b = 0; b < world.bodyCount(); ++b)
    for (double x : {d.x[b].x(), d.x[b].y(), d.x[b].z(), d.v[b].x(), d.v[b].y(), d.v[b].z(), d.q[b].w(), d.q[b].x(),
                     d.q[b].y(), d.q[b].z(), d.L_body[b].x(), d.L_body[b].y(), d.L_body[b].z()})
      out.push_back(std::bit_cast<std::uint64_t>(x));
  return out;
}

TEST(PairDamping, OneAndTwoThreadsAgreeBitForBitSlow) {
  EXPECT_TRUE(pairScopeBed(1) == pairScopeBed(2));
}

}  // namespace
}  // namespace cubepack
