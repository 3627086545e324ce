// Mass properties of shape templates (docs/physics.md §1): the solid model's closed forms, the union integration
// against single-sphere and two-sphere closed forms and its error estimate, convergence of a fine cube lattice
// to the solid cube, and which lattice spheres are surface spheres.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "cubepack/shape.hpp"

namespace cubepack {
namespace {

constexpr double kDensity = 2500.0;  // (kg/m^3)
constexpr double kEdge = 0.01;       // cube edge a (m)

TEST(MassProperties, SolidCubeIsExact) {
  // m = rho a^3, I = m a^2 / 6 about every axis: closed forms, so to rounding (1e-12).
  ShapeSpec spec;
  spec.type = ShapeSpec::Type::Cube;
  spec.sides = Vec3::Constant(kEdge);
  const ShapeTemplate t = makeTemplate(spec, kDensity, MassModel::Solid);
  const double m = kDensity * kEdge * kEdge * kEdge;
  EXPECT_NEAR(t.mass / m, 1.0, 1e-12);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(t.inertia[k] / (m * kEdge * kEdge / 6), 1.0, 1e-12) << "axis " << k;
  EXPECT_EQ(t.mass_properties.volume_error, 0.0);
}

TEST(MassProperties, SolidCuboidIsExact) {
  // m = rho abc, I_x = m (b^2 + c^2)/12 and cyclic (1e-12). Principal moments may come in any order.
  ShapeSpec spec;
  spec.type = ShapeSpec::Type::Cuboid;
  spec.sides = Vec3(0.01, 0.02, 0.03);
  const ShapeTemplate t = makeTemplate(spec, kDensity, MassModel::Solid);
  const double a = 0.01, b = 0.02, c = 0.03, m = kDensity * a * b * c;
  EXPECT_NEAR(t.mass / m, 1.0, 1e-12);
  std::vector<double> got = {t.inertia[0], t.inertia[1], t.inertia[2]};
  std::vector<double> want = {m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12};
  std::sort(got.begin(), got.end());
  std::sort(want.begin(), want.end());
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k] / want[k], 1.0, 1e-12);
}

TEST(MassProperties, UnionOfOneSphere) {
  // V = 4/3 pi R^3, I/rho = 2/5 V R^2 = 8/15 pi R^5. The integration's own error estimate must bound the true
  // error (it is the change from half resolution, an upper bound when the rule converges monotonically), and
  // the error must be below 0.5%.
  const double R = 0.004;
  ShapeSpec spec;
  spec.type = ShapeSpec::Type::Spheres;
  spec.centres = {Vec3(0.001, -0.002, 0.0005)};  // off the origin: the centre must be found too
  spec.radii = {R};
  const ShapeTemplate t = makeTemplate(spec, kDensity, MassModel::Union);
  const MassProperties& mp = t.mass_properties;
  const double V = 4.0 / 3.0 * kPi * R * R * R;
  const double I = 8.0 / 15.0 * kPi * std::pow(R, 5);
  std::printf("  sphere: V error %.3e (estimate %.3e), I error %.3e (estimate %.3e), relative %.2e / %.2e\n",
              std::abs(mp.volume - V), mp.volume_error, std::abs(mp.inertia_per_density(0, 0) - I),
              mp.inertia_error, std::abs(mp.volume - V) / V, std::abs(mp.inertia_per_density(0, 0) - I) / I);
  EXPECT_LE(std::abs(mp.volume - V), mp.volume_error);
  EXPECT_LT(std::abs(mp.volume - V) / V, 0.005);
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(std::abs(mp.inertia_per_density(k, k) - I), mp.inertia_error) << "axis " << k;
    EXPECT_LT(std::abs(mp.inertia_per_density(k, k) - I) / I, 0.005) << "axis " << k;
    EXPECT_NEAR(t.inertia[k] / (0.4 * t.mass * R * R), 1.0, 0.005) << "axis " << k;
  }
  EXPECT_NEAR(t.mass / (kDensity * V), 1.0, 0.005);
  EXPECT_LT((mp.centre - spec.centres[0]).norm(), 1e-3 * R);
  EXPECT_LT((t.shape_centre - spec.centres[0]).norm(), 1e-3 * R);
}

TEST(MassProperties, TwoOverlappingSpheresMatchLensFormula) {
  // V = V1 + V2 - V_lens with the lens of two spheres at distance d:
  //   V_lens = pi (R1 + R2 - d)^2 (d^2 + 2 d (R1 + R2) - 3 (R1 - R2)^2) / (12 d).
  // Within 0.2%: the union's integration error is ~1e-4 at the default resolution.
  const double R1 = 0.003, R2 = 0.002, d = 0.0035;
  const std::vector<Vec3> centres = {Vec3(0, 0, 0), Vec3(d / std::sqrt(3.0), d / std::sqrt(3.0), d / std::sqrt(3.0))};
  const std::vector<double> radii = {R1, R2};
  const MassProperties mp = unionMassProperties(centres, radii);
  const double lens = kPi * std::pow(R1 + R2 - d, 2) * (d * d + 2 * d * (R1 + R2) - 3 * std::pow(R1 - R2, 2)) / (12 * d);
  const double V = 4.0 / 3.0 * kPi * (R1 * R1 * R1 + R2 * R2 * R2) - lens;
  std::printf("  two spheres: V %.6e, closed form %.6e (lens %.3e), relative error %.2e, estimate %.2e\n",
              mp.volume, V, lens, std::abs(mp.volume - V) / V, mp.volume_error / V);
  EXPECT_NEAR(mp.volume / V, 1.0, 0.002);
  // Same through makeTemplate's Spheres type.
  ShapeSpec spec;
  spec.type = ShapeSpec::Type::Spheres;
  spec.centres = centres;
  spec.radii = radii;
  const ShapeTemplate t = makeTemplate(spec, kDensity, MassModel::Union);
  EXPECT_NEAR(t.mass / (kDensity * V), 1.0, 0.002);
}

TEST(MassProperties, FineLatticeConvergesToSolidCube) {
  // n^3 spheres with r = s = a/(n + 1): every sphere overlaps its neighbours by a whole radius and the envelope
  // just fits the cube. The union's deficit against the solid cube lies in the face ripples and rounded edges,
  // of depth ~r, so both the mass and the inertia errors must fall as n grows (roughly as 1/n).
  const double m_solid = kDensity * kEdge * kEdge * kEdge;
  const double I_solid = m_solid * kEdge * kEdge / 6;
  double previous_m = 1, previous_I = 1;
  for (int n : {8, 12, 16}) {
    ShapeSpec spec;
    spec.type = ShapeSpec::Type::Cube;
    spec.sides = Vec3::Constant(kEdge);
    spec.spheres_per_edge = n;
    spec.sphere_radius = kEdge / (n + 1);
    const ShapeTemplate t = makeTemplate(spec, kDensity, MassModel::Union);
    const double err_m = std::abs(t.mass - m_solid) / m_solid;
    const double err_I = std::abs(t.inertia[0] - I_solid) / I_solid;
    std::printf("  n = %2d: mass error %.4f, inertia error %.4f (estimates %.1e of V, %.1e of I), "
                "I_y/I_x - 1 = %.1e, I_z/I_x - 1 = %.1e\n",
                n, err_m, err_I, t.mass_properties.volume_error / t.mass_properties.volume,
                kDensity * t.mass_properties.inertia_error / t.inertia[0], t.inertia[1] / t.inertia[0] - 1,
                t.inertia[2] / t.inertia[0] - 1);
    EXPECT_LT(t.mass, m_solid) << "the union lies inside the cube";
    EXPECT_LT(err_m, previous_m) << "n = " << n;
    EXPECT_LT(err_I, previous_I) << "n = " << n;
    // Cubic symmetry: three equal moments, to the integration's own error estimate (the x-y midpoint grid and
    // the exact z integration treat the axes differently; twice the estimate bounds the difference of two
    // entries each within it).
    const double tol = 2 * kDensity * t.mass_properties.inertia_error;
    EXPECT_NEAR(t.inertia[1], t.inertia[0], tol);
    EXPECT_NEAR(t.inertia[2], t.inertia[0], tol);
    previous_m = err_m;
    previous_I = err_I;
  }
  // At n = 16 the union is within 10% of the solid cube in mass (r = a/17: ripples and edges cost a few %).
  EXPECT_LT(previous_m, 0.1);
}

TEST(MassProperties, UnionLatticeKeepsItsBoxSymmetry) {
  // The union of a cube lattice has three equal moments and its centre at the box's; a square cuboid two. The
  // grid integral alone gives moments that differ by up to 5e-5 of themselves; the symmetric values must lie
  // within its error estimate of the integral (unionMassProperties of the same spheres).
  for (const Vec3 sides : {Vec3(kEdge, kEdge, kEdge), Vec3(kEdge, kEdge, 2 * kEdge)}) {
    for (int n : {3, 4, 5}) {
      ShapeSpec spec;
      spec.type = sides.x() == sides.z() ? ShapeSpec::Type::Cube : ShapeSpec::Type::Cuboid;
      spec.sides = sides;
      spec.spheres_per_edge = n;
      const ShapeTemplate t = makeTemplate(spec, kDensity, MassModel::Union);
      EXPECT_EQ(t.inertia.x(), t.inertia.y()) << "n = " << n;
      if (spec.type == ShapeSpec::Type::Cube) EXPECT_EQ(t.inertia.y(), t.inertia.z()) << "n = " << n;
      EXPECT_EQ(t.shape_centre, Vec3::Zero());
      std::vector<Vec3> centres;
      std::vector<double> radii;
      std::vector<bool> surface;
      layoutSpheres(spec, centres, radii, surface);
      const MassProperties raw = unionMassProperties(centres, radii);
      for (int k = 0; k < 3; ++k)
        EXPECT_LE(std::abs(t.mass_properties.inertia_per_density(k, k) - raw.inertia_per_density(k, k)),
                  raw.inertia_error)
            << "n = " << n << ", axis " << k;
    }
  }
}

TEST(MassProperties, SurfaceSpheresOfCubeLattice) {
  // Only lattice sites with a coordinate at 0 or n - 1 can touch anything: n^3 - (n - 2)^3 of them.
  for (int n : {3, 4, 5}) {
    ShapeSpec spec;
    spec.type = ShapeSpec::Type::Cube;
    spec.sides = Vec3::Constant(kEdge);
    spec.spheres_per_edge = n;
    const ShapeTemplate t = makeTemplate(spec, kDensity, MassModel::Solid);
    EXPECT_EQ(static_cast<int>(t.centres.size()), n * n * n);
    EXPECT_EQ(t.surfaceCount(), n * n * n - (n - 2) * (n - 2) * (n - 2)) << "n = " << n;
  }
  ShapeSpec spec;
  spec.type = ShapeSpec::Type::Cube;
  spec.sides = Vec3::Constant(kEdge);
  spec.spheres_per_edge = 3;
  EXPECT_EQ(makeTemplate(spec, kDensity, MassModel::Solid).surfaceCount(), 26);
  spec.spheres_per_edge = 4;
  EXPECT_EQ(makeTemplate(spec, kDensity, MassModel::Solid).surfaceCount(), 56);
}

TEST(MassProperties, DefaultCubeLatticeFitsTheCube) {
  // Default n = 4, r = a/6: spacing s = (a - 2r)/3 = 2a/9 and the envelope reaches exactly a/2.
  ShapeSpec spec;
  spec.type = ShapeSpec::Type::Cube;
  spec.sides = Vec3::Constant(kEdge);
  const ShapeTemplate t = makeTemplate(spec, kDensity, MassModel::Solid);
  ASSERT_EQ(t.radii.size(), 64u);
  double reach = 0;
  for (std::size_t i = 0; i < t.centres.size(); ++i) {
    EXPECT_NEAR(t.radii[i], kEdge / 6, 1e-15);
    reach = std::max(reach, t.centres[i].cwiseAbs().maxCoeff() + t.radii[i]);
  }
  EXPECT_NEAR(reach, kEdge / 2, 1e-15);
}

}  // namespace
}  // namespace cubepack
