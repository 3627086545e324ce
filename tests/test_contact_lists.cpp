// The Verlet lists of element contacts (docs/step.md): between two list builds no touching pair may be
// missing from them, however the bed moves; and a bed that moves as a whole with its shaken container does not
// use up the skin by that motion, so the lists are rebuilt only as it deforms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

#include "cubepack/material.hpp"
#include "cubepack/neighbor_grid.hpp"
#include "cubepack/shape.hpp"
#include "cubepack/simulation.hpp"

#include "support/tiny_world.hpp"

namespace cubepack {
namespace {

constexpr double kEdge = 0.01;      // cube edge a (m)
constexpr double kHalfBox = 0.021;  // half the box's width (m): three cubes across and some room

struct Walls {
  std::vector<PlaneWall> planes;
};

// Element-element pairs of different bodies with a positive overlap, and element-wall pairs likewise, found
// from the bodies' poses alone (a cell grid with no skin) and the walls' displacements at the current time.
int touchingByBruteForce(const Simulation& sim, const Walls& walls) {
  std::vector<Vec3> pos;
  std::vector<double> radius;
  std::vector<int> owner;
  for (int b = 0; b < sim.bodyCount(); ++b) {
    const ShapeTemplate& shape = sim.shape(sim.bodyShape(b));
    const Quat principal_to_world = sim.orientation(b) * shape.shape_to_principal.conjugate();
    for (std::size_t k = 0; k < shape.centres.size(); ++k) {
      if (!shape.surface[k]) continue;
      pos.push_back(sim.position(b) + principal_to_world * shape.centres[k]);
      radius.push_back(shape.radii[k]);
      owner.push_back(b);
    }
  }
  PairList touching;
  buildPairList(pos, radius, owner, 0, 1, touching);
  int count = static_cast<int>(touching.size());
  for (std::size_t w = 0; w < walls.planes.size(); ++w) {
    const PlaneWall& plane = walls.planes[w];
    const Vec3 point = plane.point + sim.wallDisplacement(static_cast<int>(w), sim.time());
    for (std::size_t i = 0; i < pos.size(); ++i) count += radius[i] - (pos[i] - point).dot(plane.normal) > 0;
  }
  return count;
}

// 18 default cubes (n = 4, r = a/6) dropped into a box whose container shakes along z and x from `start` (s) on.
struct ShakenBed {
  Walls walls;
  test_support::TinyWorld sim;

  ShakenBed(double amplitude, double frequency, double start)
      : sim(test_support::tinySettings(Material{}, 1e-5, Vec3(0, 0, -9.81)),
            test_support::cube(kEdge, Material{}.density, MassModel::Union)) {
    walls.planes = {PlaneWall{Vec3::Zero(), Vec3::UnitZ(), {}},
                    PlaneWall{Vec3(-kHalfBox, 0, 0), Vec3::UnitX(), {}},
                    PlaneWall{Vec3(kHalfBox, 0, 0), -Vec3::UnitX(), {}},
                    PlaneWall{Vec3(0, -kHalfBox, 0), Vec3::UnitY(), {}},
                    PlaneWall{Vec3(0, kHalfBox, 0), -Vec3::UnitY(), {}}};
    for (const PlaneWall& w : walls.planes) sim.addWall(w);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int layer = 0; layer < 2; ++layer)
      for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col) {
          const Vec3 tilt(u(rng), u(rng), u(rng));
          sim.add({.position = Vec3((col - 1) * 1.3 * kEdge, (row - 1) * 1.3 * kEdge, 0.6 * kEdge + layer * 1.1 * kEdge),
                   .orientation = Quat(Eigen::AngleAxisd(0.05 * tilt.norm(), tilt.normalized()))});
        }
    ContainerMotion shake;
    SinusoidalMotion z, x;
    z.axis = Vec3::UnitZ();
    z.amplitude = amplitude;
    z.frequency = frequency;
    x.axis = Vec3::UnitX();
    x.amplitude = 0.5 * amplitude;
    x.frequency = 0.7 * frequency;
    shake.terms = {z, x};
    shake.start = start;
    sim.setContainerMotion(shake);
  }
};

TEST(ContactLists, HoldEveryTouchingPairOfAShakenBed) {
  // Shaken at 1 mm (2.4 skins) and 25 Hz, Gamma = 2.5 along z: the bed leaves the floor and lands again, the
  // side walls strike it. At every step the contacts the engine evaluated are all the touching pairs there are.
  ShakenBed bed(1e-3, 25, 0.01);
  long checked = 0;
  int most = 0;
  for (; checked < 6000; ++checked) {
    bed.sim.step();
    const int found = static_cast<int>(bed.sim.contacts().size());
    ASSERT_EQ(found, touchingByBruteForce(bed.sim, bed.walls)) << "at step " << bed.sim.stepCount();
    most = std::max(most, found);
  }
  std::printf("  %ld steps checked, up to %d contacts, %ld list builds\n", checked, most, bed.sim.stats().neighbor_rebuilds);
  EXPECT_GT(most, 100);  // the bed is a bed: its cubes touch each other and the walls
}

TEST(ContactLists, BedMovingWithItsContainerKeepsItsLists) {
  // Shaken gently (0.3 mm, 1.8 skins, at 10 Hz: Gamma = 0.12, the bed stays on the floor and moves with it) for
  // one period after the drop has come to rest. Each sphere moves by up to 0.6 mm, enough to use up the skin
  // twice over when each displacement counts on its own; relative to each other they hardly move.
  ShakenBed bed(3e-4, 10, 0.15);
  bed.sim.run(15000);  // the drop, up to the start of the shaking
  const long before = bed.sim.stats().neighbor_rebuilds;
  bed.sim.run(10000);
  const long during = bed.sim.stats().neighbor_rebuilds - before;
  std::printf("  %ld list builds in the shaken period (%ld in the drop)\n", during, before);
  EXPECT_LE(during, 2);
}

}  // namespace
}  // namespace cubepack
