// Contact types of hand-made pairs of cubes: one cube resting on another by a face, an edge, a vertex, or edge
// across edge, with the element contacts of a real force evaluation.
#include <gtest/gtest.h>

#include <cmath>

#include "cubepack/analysis/contact_types.hpp"
#include "cubepack/snapshot.hpp"

#include "support/tiny_world.hpp"

using namespace cubepack;
using namespace cubepack::analysis;

namespace {

constexpr double kEdge = 0.01;  // a (m)

// Smallest gap between surface spheres of two placed cubes (negative: overlap) (m).
double gap(const ShapeTemplate& t, const Vec3& xa, const Quat& qa, const Vec3& xb, const Quat& qb) {
  double g = 1e300;
  for (std::size_t i = 0; i < t.centres.size(); ++i) {
    if (!t.surface[i]) continue;
    const Vec3 ci = xa + qa * (t.shape_to_principal.conjugate() * t.centres[i]);
    for (std::size_t j = 0; j < t.centres.size(); ++j) {
      if (!t.surface[j]) continue;
      const Vec3 cj = xb + qb * (t.shape_to_principal.conjugate() * t.centres[j]);
      g = std::min(g, (ci - cj).norm() - t.radii[i] - t.radii[j]);
    }
  }
  return g;
}

// Cube A at the origin with orientation qa; cube B with orientation qb lowered from above at (bx, by) until its
// deepest element overlap is 1e-4 a; one force evaluation; the contact types of the snapshot.
ContactTypes pairOf(const Quat& qa, const Quat& qb, double bx = 0, double by = 0) {
  const ShapeTemplate t = test_support::cube(kEdge, 2500, MassModel::Solid, 4);
  double lo = 0, hi = 3 * kEdge;
  for (int it = 0; it < 100; ++it) {
    const double z = 0.5 * (lo + hi);
    (gap(t, Vec3::Zero(), qa, Vec3(bx, by, z), qb) < -1e-4 * kEdge ? lo : hi) = z;
  }
  test_support::TinyWorld sim(test_support::tinySettings(), t);
  sim.add({.orientation = qa});
  sim.add({.position = Vec3(bx, by, hi), .orientation = qb});
  sim.step();
  return contactTypes(takeSnapshot(sim, ContainerSpec{}, Vec3::Zero()));
}

Quat about(double degrees, const Vec3& axis) { return Quat(Eigen::AngleAxisd(degrees * kPi / 180, axis.normalized())); }

void expectOnly(const ContactTypes& c, ContactType type) {
  ASSERT_EQ(c.pairs.size(), 1u);
  const PairContact& p = c.pairs[0];
  std::printf("%-12s %2d element contacts, patch dimension %d, normal (%.3f %.3f %.3f)\n", contactTypeName(p.type),
              p.element_contacts, p.patch_dimension, p.normal.x(), p.normal.y(), p.normal.z());
  EXPECT_EQ(p.type, type) << contactTypeName(p.type);
  EXPECT_EQ(c.count(type), 1);
}

}  // namespace

TEST(AnalysisContactTypes, FeatureOfANormal) {
  EXPECT_EQ(cubeFeature(Vec3(0, 0, 1)), CubeFeature::Face);
  EXPECT_EQ(cubeFeature(Vec3(0.1, 0, -1)), CubeFeature::Face);          // 5.7 deg off a face normal
  EXPECT_EQ(cubeFeature(Vec3(1, 1, 0)), CubeFeature::Edge);
  EXPECT_EQ(cubeFeature(Vec3(1, std::tan(0.5), 0)), CubeFeature::Edge);  // 28.6 deg off a face normal
  EXPECT_EQ(cubeFeature(Vec3(1, 1, 1)), CubeFeature::Vertex);
  EXPECT_EQ(cubeFeature(Vec3(-1, 1, 0.5)), CubeFeature::Vertex);        // 19.5 deg off the edge plane
}

TEST(AnalysisContactTypes, FaceOnFace) {
  expectOnly(pairOf(Quat::Identity(), Quat::Identity()), ContactType::FaceFace);
  expectOnly(pairOf(Quat::Identity(), about(90, Vec3::UnitX()), 0.3 * kEdge, 0.2 * kEdge), ContactType::FaceFace);
}

TEST(AnalysisContactTypes, EdgeOnFace) {
  expectOnly(pairOf(Quat::Identity(), about(45, Vec3::UnitX())), ContactType::EdgeFace);
  expectOnly(pairOf(Quat::Identity(), about(30, Vec3::UnitY())), ContactType::EdgeFace);
  // Tilted by 5 deg only: both normals are face normals, but the contacts lie along one line.
  expectOnly(pairOf(Quat::Identity(), about(5, Vec3::UnitX())), ContactType::EdgeFace);
}

TEST(AnalysisContactTypes, VertexOnFace) {
  expectOnly(pairOf(Quat::Identity(), Quat::FromTwoVectors(Vec3(1, 1, 1).normalized(), -Vec3::UnitZ())),
             ContactType::VertexFace);
  expectOnly(pairOf(Quat::Identity(), about(40, Vec3::UnitX()) * about(35, Vec3::UnitY())), ContactType::VertexFace);
}

TEST(AnalysisContactTypes, EdgeAcrossEdge) {
  expectOnly(pairOf(about(45, Vec3::UnitX()), about(45, Vec3::UnitY())), ContactType::EdgeEdge);
  expectOnly(pairOf(about(45, Vec3::UnitX()), about(45, Vec3::UnitZ()) * about(45, Vec3::UnitY())), ContactType::EdgeEdge);
}
