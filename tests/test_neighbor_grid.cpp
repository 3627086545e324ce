// Neighbour search on the cell grid (docs/physics.md §3: cost linear in the number of spheres) against brute force.
// The list must hold exactly the pairs i < j of different owners with |x_i - x_j| < r_i + r_j + skin, rows in
// ascending order, and be identical for one and two threads.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <tuple>
#include <vector>

#include "cubepack/neighbor_grid.hpp"

namespace cubepack {
namespace {

struct Cloud {
  std::vector<Vec3> position;
  std::vector<double> radius;
  std::vector<int> owner;
  double skin = 0;
};

PairList bruteForce(const Cloud& c, const Periodicity& periodicity = {}) {
  const int n = static_cast<int>(c.position.size());
  PairList out;
  out.row_start.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) {
    out.row_start[i] = static_cast<int>(out.partner.size());
    for (int j = i + 1; j < n; ++j) {
      if (c.owner[i] == c.owner[j]) continue;
      if (periodicity.minimumImage(c.position[j] - c.position[i]).norm() < c.radius[i] + c.radius[j] + c.skin)
        out.partner.push_back(j);
    }
  }
  out.row_start[n] = static_cast<int>(out.partner.size());
  return out;
}

enum class Layout { Uniform, Clustered, Sparse };

/// n spheres with radii uniform in [0.5, 1.5] r0 and owners drawn from n/4 bodies (so many pairs share an
/// owner). Uniform: a box of side ~ the mean spacing times n^(1/3); Clustered: Gaussian blobs; Sparse: a dense
/// cloud plus points scattered a thousand box sizes away, so most grid cells are empty.
Cloud makeCloud(Layout layout, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 1);
  const double r0 = 1e-3;
  Cloud c;
  c.skin = 0.25 * r0;
  const double box = 2.2 * r0 * std::cbrt(static_cast<double>(n));
  std::vector<Vec3> blobs;
  for (int k = 0; k < 5; ++k) blobs.push_back(Vec3(u(rng), u(rng), u(rng)) * 4 * box);
  for (int i = 0; i < n; ++i) {
    Vec3 x;
    switch (layout) {
      case Layout::Uniform:
        x = Vec3(u(rng), u(rng), u(rng)) * box;
        break;
      case Layout::Clustered:
        x = blobs[i % blobs.size()] + Vec3(g(rng), g(rng), g(rng)) * 2 * r0;
        break;
      case Layout::Sparse:
        if (i % 10 == 0)
          x = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 2000 * box;
        else
          x = Vec3(u(rng), u(rng), u(rng)) * box;
        break;
    }
    c.position.push_back(x);
    c.radius.push_back(r0 * (0.5 + u(rng)));
    c.owner.push_back(static_cast<int>(u(rng) * (n / 4)));
  }
  return c;
}

void expectSameList(const PairList& got, const PairList& want, const char* what) {
  ASSERT_EQ(got.row_start.size(), want.row_start.size()) << what;
  EXPECT_EQ(got.row_start, want.row_start) << what;
  EXPECT_EQ(got.partner, want.partner) << what;
}

TEST(NeighborGrid, MatchesBruteForce) {
  int total_pairs = 0;
  for (Layout layout : {Layout::Uniform, Layout::Clustered, Layout::Sparse})
    for (unsigned seed : {1u, 2u, 3u})
      for (int n : {1, 2, 50, 800}) {
        SCOPED_TRACE(testing::Message() << "layout " << static_cast<int>(layout) << ", seed " << seed << ", n "
                                        << n);
        const Cloud c = makeCloud(layout, n, seed);
        const PairList want = bruteForce(c);
        PairList one, two;
        buildPairList(c.position, c.radius, c.owner, c.skin, 1, one);
        buildPairList(c.position, c.radius, c.owner, c.skin, 2, two);
        expectSameList(one, want, "1 thread vs brute force");
        expectSameList(two, one, "2 threads vs 1 thread");
        total_pairs += static_cast<int>(want.size());
      }
  // The configurations are not trivially empty.
  EXPECT_GT(total_pairs, 10000);
}

TEST(NeighborGrid, ReusedOutputIsOverwritten) {
  // A list built into a PairList that held another configuration's pairs must equal a fresh one.
  const Cloud a = makeCloud(Layout::Uniform, 800, 7), b = makeCloud(Layout::Clustered, 300, 8);
  PairList list;
  buildPairList(a.position, a.radius, a.owner, a.skin, 2, list);
  buildPairList(b.position, b.radius, b.owner, b.skin, 2, list);
  expectSameList(list, bruteForce(b), "reused output");
}

TEST(NeighborGrid, KeptGridIsRebuilt) {
  // A grid kept from builds of other configurations (dense and sparse, larger and smaller, periodic or not, on
  // one thread and several) gives the list of a fresh one.
  Periodicity periodic_x;
  periodic_x.periodic[0] = true;
  periodic_x.lo = Vec3::Zero();
  periodic_x.length = Vec3::Constant(2.2e-3 * std::cbrt(6000.0));
  NeighborGrid kept;
  for (const auto& [layout, n, threads, periodicity] :
       {std::tuple{Layout::Uniform, 6000, 2, Periodicity{}}, std::tuple{Layout::Sparse, 800, 1, Periodicity{}},
        std::tuple{Layout::Uniform, 6000, 3, periodic_x}, std::tuple{Layout::Clustered, 300, 2, Periodicity{}},
        std::tuple{Layout::Uniform, 5000, 1, Periodicity{}}}) {
    SCOPED_TRACE(testing::Message() << "layout " << static_cast<int>(layout) << ", n " << n);
    const Cloud c = makeCloud(layout, n, 31 + n);
    PairList fresh, reused;
    buildPairList(c.position, c.radius, c.owner, c.skin, threads, fresh, periodicity);
    buildPairList(c.position, c.radius, c.owner, c.skin, threads, reused, periodicity, &kept);
    expectSameList(reused, fresh, "kept grid vs fresh");
    EXPECT_GT(fresh.size(), std::size_t(n / 2));
  }
}

TEST(NeighborGrid, RadiiSpanningManyCells) {
  // One big sphere among small ones: the grid must not miss pairs whose reach spans several cells.
  Cloud c = makeCloud(Layout::Uniform, 400, 11);
  c.radius[0] = 20e-3;
  c.owner[0] = -1;  // a unique owner
  PairList list;
  buildPairList(c.position, c.radius, c.owner, c.skin, 2, list);
  expectSameList(list, bruteForce(c), "big sphere");
}

TEST(NeighborGrid, MatchesBruteForceAcrossPeriodicBoundaries) {
  // Periodic along x and y over the cloud's box, with positions on both sides of the period: pairs across the
  // boundary are found by their shortest image, the cells wrap (the x neighbours of an edge cell are not one
  // stretch of the cell order), and some axes are only three or four cells long.
  for (unsigned seed : {1u, 2u})
    for (int n : {50, 800}) {
      SCOPED_TRACE(testing::Message() << "seed " << seed << ", n " << n);
      Cloud c = makeCloud(Layout::Uniform, n, seed);
      Vec3 lo = c.position[0], hi = c.position[0];
      for (const Vec3& x : c.position) {
        lo = lo.cwiseMin(x);
        hi = hi.cwiseMax(x);
      }
      Periodicity periodicity;
      periodicity.periodic[0] = periodicity.periodic[1] = true;
      periodicity.lo = lo;
      periodicity.length = (hi - lo) + Vec3::Constant(1e-9);
      for (std::size_t i = 0; i < c.position.size(); i += 3) c.position[i].x() += periodicity.length.x();  // an image
      PairList one, two;
      buildPairList(c.position, c.radius, c.owner, c.skin, 1, one, periodicity);
      buildPairList(c.position, c.radius, c.owner, c.skin, 2, two, periodicity);
      const PairList want = bruteForce(c, periodicity);
      expectSameList(one, want, "1 thread vs brute force");
      expectSameList(two, one, "2 threads vs 1 thread");
      EXPECT_GT(want.size(), std::size_t(n));
    }
}

TEST(NeighborGrid, SeveralThreadsMatchBruteForce) {
  // Clouds large enough to be split between threads (the lists of the cases above are built on one), the
  // blocks' edges falling anywhere in the grid: equal and unequal radii, with and without periodic axes.
  for (bool equal_radii : {false, true})
    for (bool periodic : {false, true}) {
      SCOPED_TRACE(testing::Message() << "equal radii " << equal_radii << ", periodic " << periodic);
      Cloud c = makeCloud(Layout::Uniform, 6000, 21 + equal_radii);
      if (equal_radii) c.radius.assign(c.radius.size(), 1e-3);
      Periodicity periodicity;
      if (periodic) {
        periodicity.periodic[0] = periodicity.periodic[2] = true;
        periodicity.lo = Vec3::Zero();
        periodicity.length = Vec3::Constant(2.2e-3 * std::cbrt(6000.0));
      }
      const PairList want = bruteForce(c, periodicity);
      for (int threads : {1, 2, 3}) {
        PairList got;
        buildPairList(c.position, c.radius, c.owner, c.skin, threads, got, periodicity);
        expectSameList(got, want, "threads vs brute force");
      }
      EXPECT_GT(want.size(), std::size_t(6000));
    }
}

}  // namespace
}  // namespace cubepack
