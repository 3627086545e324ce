// The time step is deterministic: a vibrated bed of cubes ends in bitwise the same state on one thread and on
// two (docs/step.md, "Threads"), and in the state pinned below, so any change of behaviour is seen.
//
// The bed: 180 default cubes (4 spheres per edge, r = a/6, the default job's friction) in a lattice with
// small random tilts and random velocities, dropped into a box whose floor and walls shake as the container. It is
// large enough that every parallel loop of the step runs on two threads (more than 128 bodies, 4096 spheres and
// 4096 candidate pairs), and long enough that the contact lists are rebuilt and tangential histories carried.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "cubepack/material.hpp"
#include "cubepack/shape.hpp"
#include "cubepack/simulation.hpp"

namespace cubepack {
namespace {

constexpr double kEdge = 0.01;     // cube edge a (m)
constexpr double kHalfBox = 0.0325; // the box is 6.5a x 6.5a
constexpr int kSide = 6;           // cubes per lattice row
constexpr int kLayers = 5;
constexpr long kSteps = 3000;

// The state after kSteps. A build for a target with AVX and FMA (-march=native on this machine) and one for
// a plain x86-64 (the sanitizer build) differ in the last bits, so each has its own pin. Re-pin only for a
// change that deliberately alters the floating-point order of the step, and say so in its commit message.
// AVX and FMA: re-pinned when the engine stopped letting the compiler fuse multiplies and adds
// (-ffp-contract=off), which it had done in different places in different copies of the same code, and again
// when this test's own code (the bed it sets up) was compiled so too: until then the hash depended on where the
// compiler fused in this file, and changed with its optimisation level. It still differs from plain x86-64's:
// Eigen's vector code uses fused multiply-adds of its own where the target has them. Both re-pinned when a
// union cube's three moments of inertia were made exactly equal (they had differed by the grid integral's
// error, 1e-6 of themselves for this cube): the bed's cubes now turn as the symmetric tops they are.
#if defined(__FMA__)
constexpr std::uint64_t kPinnedHash = 0xefda514d7d127fd1ull;
#else
constexpr std::uint64_t kPinnedHash = 0xbfdd732eac4d7810ull;
#endif

/// FNV-1a over the bytes of doubles.
struct Hash {
  std::uint64_t h = 1469598103934665603ull;
  void add(double d) {
    unsigned char bytes[sizeof d];
    std::memcpy(bytes, &d, sizeof d);
    for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  }
  void add(const Vec3& v) {
    for (int k = 0; k < 3; ++k) add(v[k]);
  }
};

struct Outcome {
  std::uint64_t hash = 0;
  long rebuilds = 0;
  long pairs = 0;
  int touching = 0;
};

Outcome runBed(int threads) {
  SimulationSettings settings;
  settings.material.sliding_friction = 1.0;  // the default job's
  settings.wall_material.sliding_friction = 1.0;
  settings.time_step = 1e-5;
  settings.threads = threads;
  Simulation sim(settings);
  ShapeSpec spec;  // n = 4, r = a/6
  spec.type = ShapeSpec::Type::Cube;
  spec.sides = Vec3::Constant(kEdge);
  const int shape = sim.addShape(makeTemplate(spec, settings.material.density, MassModel::Union, 64));

  // Nearly aligned cubes on a lattice 1.04a apart (tilted by at most 0.02 rad, so none overlap), with random
  // velocities that close the gaps within a few hundred steps.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const double pitch = 1.04 * kEdge;
  for (int layer = 0; layer < kLayers; ++layer)
    for (int row = 0; row < kSide; ++row)
      for (int col = 0; col < kSide; ++col) {
        BodyInit b;
        b.shape = shape;
        b.position = Vec3((col - 0.5 * (kSide - 1)) * pitch, (row - 0.5 * (kSide - 1)) * pitch, 0.52 * kEdge + layer * pitch);
        const Vec3 tilt(u(rng), u(rng), u(rng));
        b.orientation = Quat(Eigen::AngleAxisd(0.02 * tilt.norm() / std::sqrt(3.0), tilt.normalized()));
        b.velocity = Vec3(0.05 * u(rng), 0.05 * u(rng), -0.05 + 0.05 * u(rng));
        b.angular_velocity = Vec3(5 * u(rng), 5 * u(rng), 5 * u(rng));
        sim.addBody(b);
      }
  sim.addWall(PlaneWall{Vec3::Zero(), Vec3::UnitZ(), {}});
  sim.addWall(PlaneWall{Vec3(-kHalfBox, 0, 0), Vec3::UnitX(), {}});
  sim.addWall(PlaneWall{Vec3(kHalfBox, 0, 0), -Vec3::UnitX(), {}});
  SinusoidalMotion own;  // one side wall has a motion of its own as well
  own.axis = Vec3::UnitY();
  own.amplitude = 1e-4;
  own.frequency = 50;
  sim.addWall(PlaneWall{Vec3(0, -kHalfBox, 0), Vec3::UnitY(), own});
  sim.addWall(PlaneWall{Vec3(0, kHalfBox, 0), -Vec3::UnitY(), {}});
  ContainerMotion shake;  // the container shakes along z and x from 5 ms on
  SinusoidalMotion z, x;
  z.axis = Vec3::UnitZ();
  z.amplitude = 1e-4;
  z.frequency = 80;
  x.axis = Vec3::UnitX();
  x.amplitude = 5e-5;
  x.frequency = 60;
  x.phase = 1.0;
  shake.terms = {z, x};
  shake.start = 0.005;
  sim.setContainerMotion(shake);

  sim.run(kSteps);

  const Simulation::DynamicState d = sim.dynamicState();
  Hash hash;
  for (int b = 0; b < sim.bodyCount(); ++b) {
    hash.add(d.x[b]);
    hash.add(d.q[b].w());
    hash.add(d.q[b].vec());
    hash.add(d.v[b]);
    hash.add(d.L_body[b]);
  }
  Outcome out;
  out.hash = hash.h;
  out.rebuilds = sim.stats().neighbor_rebuilds;
  out.pairs = sim.stats().pair_count;
  out.touching = static_cast<int>(sim.contacts().size());
  return out;
}

TEST(Determinism, VibratedBedHashIsTheSameOnOneAndTwoThreadsAndPinned) {
  const auto t0 = std::chrono::steady_clock::now();
  const Outcome one = runBed(1);
  const auto t1 = std::chrono::steady_clock::now();
  const Outcome two = runBed(2);
  const auto t2 = std::chrono::steady_clock::now();
  std::printf("  wall time: %.2f s on 1 thread, %.2f s on 2\n", std::chrono::duration<double>(t1 - t0).count(),
              std::chrono::duration<double>(t2 - t1).count());
  std::printf("  1 thread: hash 0x%016llx, %ld list builds, %ld candidates, %d contacts\n",
              static_cast<unsigned long long>(one.hash), one.rebuilds, one.pairs, one.touching);
  std::printf("  2 threads: hash 0x%016llx\n", static_cast<unsigned long long>(two.hash));
  // The bed must exercise what the test is about: many contacts, and lists rebuilt on the way.
  EXPECT_GT(one.touching, 500);
  EXPECT_GT(one.rebuilds, 3);
  EXPECT_EQ(one.hash, two.hash) << "the result depends on the thread count";
  EXPECT_EQ(one.hash, kPinnedHash) << "the step's result changed";
}

}  // namespace
}  // namespace cubepack
