// Analysis of a simple-cubic crystal of aligned cubes in face contact: every measure has an exact value.
#include <gtest/gtest.h>

#include <cmath>

#include "cubepack/analysis/packing_analysis.hpp"
#include "cubepack/snapshot.hpp"

#include "support/tiny_world.hpp"

using namespace cubepack;
using namespace cubepack::analysis;

namespace {

constexpr double kEdge = 0.01;          // a (m)
constexpr int kSide = 11;               // cubes along each axis
constexpr double kOverlap = 1e-4;       // lattice spacing a (1 - kOverlap): faces overlap by 1e-4 a

// 11 x 11 x 11 cubes (n = 4 element spheres per edge) on a floor at z = 0 in a box of 11 a, with the element
// contacts of a real force evaluation.
Snapshot crystal() {
  SimulationSettings settings = test_support::tinySettings();
  settings.threads = 2;
  test_support::TinyWorld sim(settings, test_support::cube(kEdge, 2500, MassModel::Solid, 4));
  const double s = kEdge * (1 - kOverlap);
  for (int i = 0; i < kSide; ++i)
    for (int j = 0; j < kSide; ++j)
      for (int k = 0; k < kSide; ++k) sim.add({.position = Vec3((i - 5) * s, (j - 5) * s, 0.5 * kEdge + k * s)});
  sim.step();
  ContainerSpec box;
  box.width = box.depth = kSide * kEdge;
  box.floor_z = 0;
  return takeSnapshot(sim, box, Vec3::Zero());
}

const Snapshot& theCrystal() {
  static const Snapshot s = crystal();
  return s;
}

AnalysisSettings crystalSettings() {
  AnalysisSettings settings;
  settings.density.samples = 200000;
  settings.rdf.r_max = 2.2;
  settings.rdf.bin_width = 0.05;
  return settings;
}

}  // namespace

TEST(AnalysisCrystal, BedHeightAndRegion) {
  const PackingAnalysis r = analyzePacking(theCrystal(), crystalSettings());
  EXPECT_DOUBLE_EQ(r.length_scale, kEdge);
  // The top of every column is the top face of the highest layer: 10 spacings above the first centre + a.
  const double top = 10 * kEdge * (1 - kOverlap) + kEdge;
  EXPECT_NEAR(r.bed.height, top, 1e-9);  // the step moves the top layer by ~1e-10 m
  EXPECT_EQ(r.bed.columns, kSide * kSide);
  EXPECT_EQ(r.bed.empty_columns, 0);
  EXPECT_NEAR(r.region.lo.x(), -3.5 * kEdge, 1e-12);
  EXPECT_NEAR(r.region.hi.y(), 3.5 * kEdge, 1e-12);
  EXPECT_NEAR(r.region.lo.z(), 2 * kEdge, 1e-12);
  EXPECT_NEAR(r.region.hi.z(), top - 2 * kEdge, 1e-9);
  // Whole bed: 11^3 a^3 over (11 a)^2 x bed height.
  EXPECT_NEAR(r.whole_bed_density, kSide * kEdge / top, 1e-8);
}

TEST(AnalysisCrystal, DensityIsOneInside) {
  const PackingAnalysis r = analyzePacking(theCrystal(), crystalSettings());
  // Overlapping cubes fill space: every sample point is in a cube, so the estimate is 1 with zero error.
  EXPECT_EQ(r.density.samples, 200000);
  EXPECT_DOUBLE_EQ(r.density.solid, 1.0);
  EXPECT_DOUBLE_EQ(r.density.solid_error, 0.0);
  // The union of 4x4x4 spheres r = a/6 leaves gaps along the edges and in the lattice cells; their hull (the
  // rounded cube) only along the edges where four cubes meet. Union inside hull inside cube, at every point.
  EXPECT_LT(r.density.sphere_union, 0.99);
  EXPECT_GT(r.density.sphere_union, 0.8);
  EXPECT_GT(r.density.hull, r.density.sphere_union);
  EXPECT_LT(r.density.hull, 1.0);
  std::printf("crystal: hull density %.4f +- %.4f, sphere union %.4f +- %.4f\n", r.density.hull, r.density.hull_error,
              r.density.sphere_union, r.density.sphere_union_error);
}

TEST(AnalysisCrystal, CoordinationSixInside) {
  const PackingAnalysis r = analyzePacking(theCrystal(), crystalSettings());
  const Coordination& c = r.coordination;
  EXPECT_EQ(c.bodies_in_region, 7 * 7 * 7);
  EXPECT_DOUBLE_EQ(c.mean_in_region, 6.0);
  // Corners 3, edges 4, faces 5, interior 6.
  ASSERT_EQ(c.histogram.size(), 7u);
  EXPECT_EQ(c.histogram[3], 8);
  EXPECT_EQ(c.histogram[4], 12 * 9);
  EXPECT_EQ(c.histogram[5], 6 * 81);
  EXPECT_EQ(c.histogram[6], 729);
  EXPECT_EQ(c.touching_pairs, 3 * kSide * kSide * (kSide - 1));
  EXPECT_EQ(c.bodies_touching_walls, 0);  // no walls in the simulation
}

TEST(AnalysisCrystal, PerfectOrder) {
  const PackingAnalysis r = analyzePacking(theCrystal(), crystalSettings());
  EXPECT_NEAR(r.orientation.p4, 1.0, 1e-12);
  EXPECT_NEAR(r.orientation.s2, 1.0, 1e-12);
  EXPECT_NEAR(r.orientation_all.p4, 1.0, 1e-12);
  EXPECT_NEAR(r.orientation.mean_tilt, 0.0, 1e-7);
  EXPECT_EQ(r.orientation.bodies.size(), 343u);
}

TEST(AnalysisCrystal, RdfPeaksAtLatticeDistances) {
  const PackingAnalysis r = analyzePacking(theCrystal(), crystalSettings());
  const RadialDistribution& g = r.rdf;
  // The region, [-3.5a, 3.5a]^2 x [2a, 9a], lies 2a inside the crystal on every face, so a reference needs only
  // lie r_max - 2a = 0.2a inside it: its neighbours outside the region are the crystal's.
  EXPECT_EQ(g.reference_bodies, 343);  // centres in [-3.3a, 3.3a]^2 x [2.2a, 8.8a]
  ASSERT_EQ(g.r.size(), 44u);
  // Shell k covers [0.05k, 0.05(k+1)) a; neighbours at (1 - 1e-4) x {1, sqrt2, sqrt3, 2} a, 6, 12, 8, 6 of them.
  const int peak[4] = {19, 28, 34, 39};
  const int neighbours[4] = {6, 12, 8, 6};
  for (std::size_t k = 0; k < g.r.size(); ++k) {
    long expected = 0;
    for (int p = 0; p < 4; ++p)
      if (static_cast<int>(k) == peak[p]) expected = 343L * neighbours[p];
    EXPECT_EQ(g.counts[k], expected) << "shell " << k;
    if (expected > 0) {
      EXPECT_GT(g.g[k], 2.0);  // 6 neighbours at 2a: g = 6 / (4 pi 4 x 0.05) = 2.4
    }
  }
}

TEST(AnalysisCrystal, FaceFaceContactsOnly) {
  const PackingAnalysis r = analyzePacking(theCrystal(), crystalSettings());
  EXPECT_EQ(r.contact_types.count(ContactType::FaceFace), 3L * kSide * kSide * (kSide - 1));
  for (ContactType t : {ContactType::EdgeFace, ContactType::VertexFace, ContactType::EdgeEdge, ContactType::Other})
    EXPECT_EQ(r.contact_types.count(t), 0) << contactTypeName(t);
  for (const PairContact& p : r.contact_types.pairs) EXPECT_EQ(p.element_contacts, 16);
}

TEST(AnalysisCrystal, SameResultWithOneAndTwoThreads) {
  AnalysisSettings one = crystalSettings(), two = crystalSettings();
  one.threads = 1;
  two.threads = 2;
  const PackingAnalysis a = analyzePacking(theCrystal(), one), b = analyzePacking(theCrystal(), two);
  EXPECT_EQ(a.bed.height, b.bed.height);
  EXPECT_EQ(a.density.hull, b.density.hull);
  EXPECT_EQ(a.density.sphere_union, b.density.sphere_union);
  EXPECT_EQ(a.rdf.counts, b.rdf.counts);
  EXPECT_EQ(a.rdf.g, b.rdf.g);
  EXPECT_EQ(a.coordination.per_body, b.coordination.per_body);
  EXPECT_EQ(a.orientation.p4, b.orientation.p4);
  EXPECT_EQ(a.contact_types.counts, b.contact_types.counts);
}
