// The order profile against the distance from the walls, on packings whose answer is known: an aligned crystal
// (every cube lies with a face on every wall), random orientations (the fraction 3 (1 - cos 10 deg) that chance
// gives), and cubes placed at chosen distances.
#include <gtest/gtest.h>

#include <cmath>

#include "constructed_packings.hpp"
#include "cubepack/analysis/wall_order.hpp"

namespace {

using namespace cubepack;
using namespace cubepack::analysis;
using constructed::kCubeEdge;

constexpr double kTenDegrees = 10 * 3.14159265358979323846 / 180;

int cubesIn(const std::vector<WallOrderLayer>& layers) {
  int n = 0;
  for (const auto& layer : layers) n += layer.cubes;
  return n;
}

TEST(WallOrder, AnAlignedCrystalLiesOnEveryWallInEveryLayer) {
  const Snapshot crystal = constructed::alignedCrystal(6, 6, 4);
  const WallOrderProfile profile = wallOrderProfile(crystal, kCubeEdge, 4 * kCubeEdge);
  EXPECT_DOUBLE_EQ(profile.layer_width, 0.5 * kCubeEdge);
  EXPECT_DOUBLE_EQ(profile.alignment_angle, kTenDegrees);
  // Every cube is counted once in each profile.
  EXPECT_EQ(cubesIn(profile.side), 6 * 6 * 4);
  EXPECT_EQ(cubesIn(profile.floor), 6 * 6 * 4);
  for (const auto* layers : {&profile.side, &profile.floor})
    for (const auto& layer : *layers) {
      if (layer.cubes == 0) continue;
      EXPECT_DOUBLE_EQ(layer.aligned, 1.0) << "at " << layer.distance / kCubeEdge << " a";
      EXPECT_NEAR(layer.p4, 1.0, 1e-9);
    }
  // The four rows of cubes, about a apart, fall in four of the eight layers of width a/2 below 4 a, 36 each.
  ASSERT_EQ(profile.floor.size(), 8u);
  int filled = 0;
  for (const auto& layer : profile.floor) {
    if (layer.cubes == 0) {
      EXPECT_TRUE(std::isnan(layer.aligned));
      continue;
    }
    ++filled;
    EXPECT_EQ(layer.cubes, 36);
  }
  EXPECT_EQ(filled, 4);
  EXPECT_DOUBLE_EQ(alignedWithin(profile.floor, kCubeEdge), 1.0);
}

TEST(WallOrder, RandomOrientationsAreAlignedAsOftenAsChanceSays) {
  const Snapshot random = constructed::randomLattice(16, 16, 8, 11);
  const WallOrderProfile profile = wallOrderProfile(random, kCubeEdge, 20 * kCubeEdge);
  const double expected = randomAlignedFraction(kTenDegrees);
  EXPECT_NEAR(expected, 0.045577, 1e-6);
  for (const auto* layers : {&profile.side, &profile.floor}) {
    double aligned = 0;
    int cubes = 0;
    for (const auto& layer : *layers) {
      if (layer.cubes == 0) continue;
      aligned += layer.aligned * layer.cubes;
      cubes += layer.cubes;
    }
    ASSERT_EQ(cubes, 16 * 16 * 8);
    // Binomial: within four standard deviations of chance (a failure once in ~16 000 seeds).
    const double sd = std::sqrt(expected * (1 - expected) / cubes);
    EXPECT_NEAR(aligned / cubes, expected, 4 * sd);
    // Random orientations show little cubic order in a layer (P4 of n random cubes is of order 2.3 sqrt(4/(21n))).
    for (const auto& layer : *layers) {
      if (layer.cubes >= 100) {
        EXPECT_LT(layer.p4, 5 * std::sqrt(4.0 / (21.0 * layer.cubes)));
      }
    }
  }
}

TEST(WallOrder, EachCubeCountsInTheLayerOfItsDistanceFromTheNearestWallAndItsPlane) {
  Snapshot s;
  s.shapes.push_back(constructed::cubeTemplate());
  s.container.type = ContainerSpec::Type::Box;
  s.container.width = 10 * kCubeEdge;
  s.container.depth = 6 * kCubeEdge;
  const double a = kCubeEdge;
  auto add = [&](const Vec3& position, const Quat& orientation) {
    s.shape.push_back(0);
    s.position.push_back(position);
    s.orientation.push_back(orientation);
    s.velocity.push_back(Vec3::Zero());
    s.angular_velocity.push_back(Vec3::Zero());
  };
  const Quat tilted_about_z(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));    // 17 deg about z: faces off x and y walls
  const Quat slightly_about_z(Eigen::AngleAxisd(0.1, Vec3::UnitZ()));  // 5.7 deg: still on them
  add(Vec3(-5 * a + 0.7 * a, 0, 2.2 * a), Quat::Identity());   // 0.7 a from the -x wall: layer 1, aligned
  add(Vec3(0, 3 * a - 0.2 * a, 0.6 * a), tilted_about_z);      // 0.2 a from the +y wall: layer 0, not aligned
  add(Vec3(4 * a, 1.5 * a, 0.6 * a), slightly_about_z);        // 1.0 a from the +x wall: layer 2, aligned
  const WallOrderProfile profile = wallOrderProfile(s, a, 3 * a);
  ASSERT_EQ(profile.side.size(), 6u);  // out to the middle of the 6a depth
  EXPECT_EQ(profile.side[0].cubes, 1);
  EXPECT_DOUBLE_EQ(profile.side[0].aligned, 0.0);
  EXPECT_EQ(profile.side[1].cubes, 1);
  EXPECT_DOUBLE_EQ(profile.side[1].aligned, 1.0);
  EXPECT_EQ(profile.side[2].cubes, 1);
  EXPECT_DOUBLE_EQ(profile.side[2].aligned, 1.0);
  EXPECT_NEAR(profile.side[2].distance, 1.25 * a, 1e-12);
  // From the floor: rotations about z keep every cube's face on the floor.
  EXPECT_EQ(profile.floor[1].cubes, 2);
  EXPECT_DOUBLE_EQ(profile.floor[1].aligned, 1.0);
  EXPECT_EQ(profile.floor[4].cubes, 1);
  EXPECT_DOUBLE_EQ(alignedWithin(profile.side, a), 0.5);  // the first two layers: one of two cubes

  // A periodic container has no side walls; cubes above the bed height are left out.
  s.container.type = ContainerSpec::Type::Periodic;
  const WallOrderProfile periodic = wallOrderProfile(s, a, 1.0 * a);
  EXPECT_TRUE(periodic.side.empty());
  EXPECT_EQ(cubesIn(periodic.floor), 2);
}

}  // namespace
