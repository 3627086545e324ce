// Analysis of random configurations: orientation order of isotropic cubes, g(r) of an ideal gas, the density of
// a cube cut by the region's boundary, the IPF colour's symmetry, and thread-count independence.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "cubepack/analysis/body_geometry.hpp"
#include "cubepack/analysis/ipf_color.hpp"
#include "cubepack/analysis/orientation_order.hpp"
#include "cubepack/analysis/packing_analysis.hpp"
#include "cubepack/random_insertion.hpp"

using namespace cubepack;
using namespace cubepack::analysis;

namespace {

constexpr double kEdge = 0.01;  // a (m)

ShapeTemplate cubeTemplate(MassModel model = MassModel::Solid) {
  ShapeSpec spec;
  spec.type = ShapeSpec::Type::Cube;
  spec.sides = Vec3::Constant(kEdge);
  spec.spheres_per_edge = 4;
  return makeTemplate(spec, 2500, model, 128);
}

// Bodies of one cube template at the given poses, no contacts, in a box container of `width` with floor 0.
Snapshot snapshotOf(const ShapeTemplate& t, const std::vector<Vec3>& x, const std::vector<Quat>& q, double width) {
  Snapshot s;
  s.shapes.push_back(t);
  s.position = x;
  s.orientation = q;
  s.shape.assign(x.size(), 0);
  s.velocity.assign(x.size(), Vec3::Zero());
  s.angular_velocity.assign(x.size(), Vec3::Zero());
  s.container.width = s.container.depth = width;
  return s;
}

std::vector<Quat> randomRotations(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Quat> q;
  for (int i = 0; i < n; ++i) q.push_back(uniformRandomRotation(rng));
  return q;
}

Vec3 randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  return Vec3(normal(rng), normal(rng), normal(rng)).normalized();
}

// The 24 proper rotations of a cube: signed permutation matrices of determinant +1.
std::vector<Quat> cubeRotations() {
  std::vector<Quat> out;
  int perm[3] = {0, 1, 2};
  do {
    for (int signs = 0; signs < 8; ++signs) {
      Mat3 m = Mat3::Zero();
      for (int i = 0; i < 3; ++i) m(perm[i], i) = (signs >> i & 1) ? -1 : 1;
      if (m.determinant() > 0) out.emplace_back(m);
    }
  } while (std::next_permutation(perm, perm + 3));
  return out;
}

}  // namespace

// S2 of isotropic cubes: the axis nearest z has c = max_k |u_k.z|, the largest |component| of a uniform unit
// vector, so Q -> diag(-q/2, -q/2, q) with q = (3<c^2> - 1)/2, not 0. Its spread for N cubes is the standard
// deviation of (3c^2 - 1)/2 over sqrt(N); both from an independent Monte Carlo of unit vectors.
TEST(AnalysisRandomOrientation, NematicOrderAtItsIsotropicValue) {
  std::mt19937_64 rng(7);
  double m1 = 0, m2 = 0;
  const int samples = 400000;
  for (int i = 0; i < samples; ++i) {
    const double c = randomUnit(rng).cwiseAbs().maxCoeff();
    const double y = 1.5 * c * c - 0.5;
    m1 += y;
    m2 += y * y;
  }
  m1 /= samples;
  const double sd = std::sqrt(m2 / samples - m1 * m1);
  const int n = 2000;
  const double s2 = nematicOrder(randomRotations(n, 11));
  std::printf("isotropic S2: expected %.4f, spread %.4f for N = %d; measured %.4f\n", m1, sd / std::sqrt(n), n, s2);
  EXPECT_NEAR(m1, 0.5512, 0.003);  // also from a separate Monte Carlo of 4e5 vectors
  // The largest eigenvalue sits on the zz component plus fluctuations of the same order: 4 sigma.
  EXPECT_NEAR(s2, m1, 4 * sd / std::sqrt(n));
}

// P4 at fixed n averages (5 sum x^4 - 3)/2 over cubes, mean 0 and variance 4/21 per cube for isotropic cubes;
// the maximum over n of N cubes is biased upwards by a few standard deviations sqrt(4/(21 N)). Check: it is
// positive and small, scales as 1/sqrt(N), and the optimiser finds the maximum of a brute-force scan.
TEST(AnalysisRandomOrientation, CubaticOrderFiniteSizeBias) {
  const int sets = 40;
  double mean_ratio[2];
  const int sizes[2] = {250, 1000};
  for (int k = 0; k < 2; ++k) {
    const int n = sizes[k];
    double sum = 0, sum2 = 0;
    for (int s = 0; s < sets; ++s) {
      const double p4 = cubaticOrder(randomRotations(n, 1000 * k + s));
      EXPECT_GT(p4, 0);
      sum += p4;
      sum2 += p4 * p4;
    }
    const double mean = sum / sets, sd = std::sqrt(sum2 / sets - mean * mean);
    const double sigma = std::sqrt(4.0 / 21.0 / n);
    mean_ratio[k] = mean / sigma;
    std::printf("isotropic P4, N = %d: mean %.4f, sd %.4f over %d sets; fixed-n sigma %.4f, mean/sigma %.2f\n", n,
                mean, sd, sets, sigma, mean / sigma);
    EXPECT_LT(mean, 5 * sigma);
    EXPECT_GT(mean, 1 * sigma);
  }
  // The bias in units of sigma does not depend on N.
  EXPECT_NEAR(mean_ratio[0], mean_ratio[1], 0.5);

  // Brute force over 40000 directions spread evenly on the sphere.
  const std::vector<Quat> q = randomRotations(500, 99);
  Vec3 director;
  const double p4 = cubaticOrder(q, &director);
  double brute = -1;
  const int m = 40000;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int s = 0; s < m; ++s) {
    const double z = 1.0 - (s + 0.5) / m, rho = std::sqrt(1 - z * z);
    const Vec3 n(rho * std::cos(golden * s), rho * std::sin(golden * s), z);
    double f = 0;
    for (const Quat& o : q)
      for (const Vec3& u : cubeAxes(o)) {
        const double x = u.dot(n);
        f += 35 * x * x * x * x - 30 * x * x + 3;
      }
    brute = std::max(brute, f / (14.0 * q.size()));
  }
  std::printf("P4 optimiser %.6f, brute-force scan %.6f\n", p4, brute);
  EXPECT_GE(p4, brute - 1e-12);
  EXPECT_LT(p4 - brute, 0.01);
}

TEST(AnalysisRandomOrientation, TiltRangeAndAlignedLimit) {
  for (const Quat& q : randomRotations(2000, 5)) {
    const double t = tiltFromZ(q);
    EXPECT_GE(t, 0);
    EXPECT_LE(t, std::acos(1 / std::sqrt(3.0)) + 1e-12);
  }
  // Cubes sharing one orientation (any) have P4 = 1.
  const Quat q = randomRotations(1, 3)[0];
  EXPECT_NEAR(cubaticOrder(std::vector<Quat>(50, q)), 1.0, 1e-10);
}

// Ideal gas: centres uniform in the region, no contacts; g should be 1 in every shell. The shells of one
// configuration share a common fluctuation (how many centres happen to lie about the references, ~1/sqrt(N_ref)
// relative), which the per-shell pair-count error does not include; so the test averages R independent
// configurations and compares with their scatter, and checks that the pair-count error matches the scatter
// where pair counting dominates (r <= 1.05 a).
TEST(AnalysisIdealGas, RdfIsOne) {
  const int n = 20000, runs = 10;
  const double side = 20 * kEdge;
  const SamplingRegion region = boxRegion(Vec3(-side / 2, -side / 2, 0), Vec3(side / 2, side / 2, side));
  RdfSettings settings;
  settings.r_max = 3;
  settings.bin_width = 0.1;
  const ShapeTemplate t = cubeTemplate();
  std::vector<std::vector<double>> g;
  std::vector<double> error;
  for (int run = 0; run < runs; ++run) {
    std::mt19937_64 rng(2024 + run);
    std::uniform_real_distribution<double> u(0, side);
    std::vector<Vec3> x;
    for (int i = 0; i < n; ++i) x.emplace_back(u(rng) - side / 2, u(rng) - side / 2, u(rng));
    const Snapshot s = snapshotOf(t, x, std::vector<Quat>(n, Quat::Identity()), side);
    const RadialDistribution g1 = radialDistribution(s, region, kEdge, settings, 1);
    if (run == 0) {
      const RadialDistribution g2 = radialDistribution(s, region, kEdge, settings, 2);
      EXPECT_EQ(g1.counts, g2.counts);
      EXPECT_EQ(g1.region_bodies, n);
      EXPECT_EQ(g1.reference_bodies > 6000 && g1.reference_bodies < 7700, true);  // 0.343 n expected
      error = g1.g_error;
    }
    g.push_back(g1.g);
  }
  const std::size_t bins = g[0].size();
  ASSERT_EQ(bins, 30u);
  double worst = 0;
  for (std::size_t k = 0; k < bins; ++k) {
    double mean = 0, var = 0;
    for (const auto& run : g) mean += run[k] / runs;
    for (const auto& run : g) var += (run[k] - mean) * (run[k] - mean) / (runs - 1);
    const double sd = std::sqrt(var), z = (mean - 1) / (sd / std::sqrt(runs));
    worst = std::max(worst, std::abs(z));
    std::printf("r = %.2f a: <g> = %.4f, scatter %.4f, pair-count error %.4f, z = %+.2f\n", (k + 0.5) * 0.1, mean, sd,
                error[k], z);
    EXPECT_LT(std::abs(z), 5.0) << "shell " << k;  // t with 9 degrees of freedom
    if ((k + 0.5) * 0.1 >= 0.5) {
      EXPECT_NEAR(mean, 1.0, 0.01) << "shell " << k;
    }
    if ((k + 0.5) * 0.1 <= 1.05) {
      EXPECT_GT(error[k] / sd, 0.5) << "shell " << k;
      EXPECT_LT(error[k] / sd, 2.0) << "shell " << k;
    }
  }
  std::printf("ideal gas: worst |<g> - 1| / standard error of the mean over %d runs: %.2f\n", runs, worst);
}

// The hull of the default cube's spheres (n = 4, r = a/6): the box their centres span, of edge c = a - 2r = 2a/3,
// grown by r: c^3 + 6 c^2 r + 3 pi c r^2 + 4/3 pi r^3 = 8/27 + 4/9 + pi/18 + pi/162 (in a^3).
constexpr double kRoundedCube = 8.0 / 27 + 4.0 / 9 + kPi / 18 + kPi / 162;

TEST(AnalysisDensity, HullOfTheLatticeCubeIsTheRoundedCube) {
  const ShapeGeometry g = shapeGeometry(cubeTemplate(MassModel::Union));
  EXPECT_NEAR(g.hull_volume / std::pow(kEdge, 3), kRoundedCube, 1e-12);
  EXPECT_NEAR(g.hull_radius, kEdge / 6, 1e-15);
  EXPECT_NEAR(g.hull_core_half.x(), kEdge / 3, 1e-15);
  // A cluster whose centres do not fill their bounding box (three spheres in an L) has no hull computed.
  ShapeSpec spec;
  spec.type = ShapeSpec::Type::Spheres;
  spec.centres = {Vec3::Zero(), Vec3(kEdge, 0, 0), Vec3(0, kEdge, 0)};
  spec.radii = {kEdge / 2, kEdge / 2, kEdge / 2};
  EXPECT_TRUE(std::isnan(shapeGeometry(makeTemplate(spec, 2500, MassModel::Union, 64)).hull_volume));
}

// One cube cut by the region's boundary: the measured volume rho V of each of the three equals the exact
// intersection.
TEST(AnalysisDensity, PartialVolumeOfOneCube) {
  const ShapeTemplate t = cubeTemplate(MassModel::Union);
  const double a3 = std::pow(kEdge, 3);
  DensitySettings settings;
  settings.samples = 1000000;
  struct Case {
    const char* name;
    Quat q;
    SamplingRegion region;
    double inside;         // exact volume of the true cube in the region (m^3)
    double part;           // fraction of the hull and of the sphere union in the region, by symmetry (-)
  };
  const Quat turned(Eigen::AngleAxisd(kPi / 4, Vec3::UnitZ()));
  const std::vector<Case> cases = {
      {"half, box", Quat::Identity(), boxRegion(Vec3(0, -kEdge, -kEdge), Vec3(2 * kEdge, kEdge, kEdge)), a3 / 2, 0.5},
      {"half, turned 45 deg", turned, boxRegion(Vec3(0, -kEdge, -kEdge), Vec3(2 * kEdge, kEdge, kEdge)), a3 / 2, 0.5},
      {"eighth, box corner", Quat::Identity(), boxRegion(Vec3::Zero(), Vec3::Constant(2 * kEdge)), a3 / 8, 0.125},
      {"half, cylinder", Quat::Identity(), cylinderRegion(0, 0, 2 * kEdge, 0, 2 * kEdge), a3 / 2, 0.5},
  };
  for (const Case& c : cases) {
    const Snapshot s = snapshotOf(t, {Vec3::Zero()}, {c.q}, 4 * kEdge);
    const PackingDensity d = packingDensity(s, c.region, settings);
    const double v = d.region_volume;
    std::printf("%-20s solid %.5f +- %.5f a^3 (exact %.5f); hull %.5f +- %.5f a^3 (exact %.5f); "
                "sphere union %.5f +- %.5f a^3 (exact %.5f)\n",
                c.name, d.solid * v / a3, d.solid_error * v / a3, c.inside / a3, d.hull * v / a3, d.hull_error * v / a3,
                c.part * kRoundedCube, d.sphere_union * v / a3, d.sphere_union_error * v / a3,
                c.part * t.mass_properties.volume / a3);
    EXPECT_NEAR(d.solid * v, c.inside, 4 * d.solid_error * v) << c.name;
    EXPECT_NEAR(d.hull * v, c.part * kRoundedCube * a3, 4 * d.hull_error * v) << c.name;
    EXPECT_NEAR(d.sphere_union * v, c.part * t.mass_properties.volume,
                4 * d.sphere_union_error * v + t.mass_properties.volume_error)
        << c.name;
  }
}

TEST(AnalysisIpfColor, CornersAndCubeSymmetry) {
  // The orientation that brings body direction d onto world z has IPF direction d.
  auto bringing = [](const Vec3& d) { return Quat::FromTwoVectors(d.normalized(), Vec3::UnitZ()); };
  EXPECT_LT((ipfColor(Quat::Identity()) - Vec3(1, 0, 0)).norm(), 1e-12);
  EXPECT_LT((ipfColor(bringing(Vec3(1, 0, 1))) - Vec3(0, 1, 0)).norm(), 1e-12);
  EXPECT_LT((ipfColor(bringing(Vec3(1, 1, 1))) - Vec3(0, 0, 1)).norm(), 1e-12);
  EXPECT_LT((ipfColor(bringing(Vec3(0, -1, 1))) - Vec3(0, 1, 0)).norm(), 1e-12);  // an equivalent <101>
  EXPECT_LT((ipfColor(bringing(Vec3(-1, 1, -1))) - Vec3(0, 0, 1)).norm(), 1e-12);

  const std::vector<Quat> group = cubeRotations();
  ASSERT_EQ(group.size(), 24u);
  int changed = 0;
  for (const Quat& q : randomRotations(200, 17)) {
    const Vec3 c = ipfColor(q);
    EXPECT_GE(c.minCoeff(), 0);
    EXPECT_LE(c.maxCoeff(), 1 + 1e-15);
    for (const Quat& g : group) EXPECT_LT((ipfColor(q * g) - c).norm(), 1e-9);
    // A rotation that is not a cube symmetry generally changes it.
    changed += (ipfColor(q * Quat(Eigen::AngleAxisd(0.3, Vec3::UnitX()))) - c).norm() > 1e-3;
  }
  EXPECT_GT(changed, 150);
}

TEST(AnalysisThreads, SameResultWithOneAndTwoThreads) {
  const int n = 3000;
  const double side = 12 * kEdge;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> x;
  for (int i = 0; i < n; ++i) x.emplace_back((u(rng) - 0.5) * side, (u(rng) - 0.5) * side, u(rng) * side);
  const Snapshot s = snapshotOf(cubeTemplate(), x, randomRotations(n, 4), side);
  AnalysisSettings one, two;
  one.density.samples = two.density.samples = 300000;
  one.threads = 1;
  two.threads = 2;
  const PackingAnalysis a = analyzePacking(s, one), b = analyzePacking(s, two);
  EXPECT_EQ(a.bed.height, b.bed.height);
  EXPECT_EQ(a.density.solid, b.density.solid);
  EXPECT_EQ(a.density.hull, b.density.hull);
  EXPECT_EQ(a.density.sphere_union, b.density.sphere_union);
  EXPECT_EQ(a.rdf.counts, b.rdf.counts);
  EXPECT_EQ(a.orientation.p4, b.orientation.p4);
  EXPECT_EQ(a.orientation.s2, b.orientation.s2);
  std::printf("random gas of %d cubes: bed %.3f a, density %.4f +- %.4f, whole bed %.4f, P4 %.4f, S2 %.4f\n", n,
              a.bed.height / kEdge, a.density.solid, a.density.solid_error, a.whole_bed_density, a.orientation.p4,
              a.orientation.s2);
}
