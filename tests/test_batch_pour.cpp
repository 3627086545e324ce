// The pour in batches (docs/physics.md §5): every particle goes in, each batch clear of the bed; the impact
// speed is bounded by the free fall of one batch whatever the count, while a column's grows with it; the time
// step does not grow with the count; the result does not depend on the thread count, and a pour stopped
// mid-way and restored from its state ends bit for bit as the one that went on.
//
// Small cubes of 2 spheres per edge (8 surface spheres) keep each pour to a second or two of wall time.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "cubepack/random_insertion.hpp"
#include "cubepack/vibrated_packing.hpp"

namespace cubepack {
namespace {

constexpr double kEdge = 0.01;  // a (m)

PackingJob pourJob(int count, PourMethod method, double width = 4 * kEdge) {
  PackingJob job;
  job.particle.type = ShapeSpec::Type::Cube;
  job.particle.sides = Vec3::Constant(kEdge);
  job.particle.spheres_per_edge = 2;
  job.count = count;
  job.container.width = job.container.depth = width;
  job.pour.method = method;
  job.pour.settle = {1e-3, 0.02, 5};  // the pour's end is not under test: settle loosely
  job.probe_samples = 200;
  job.simulation.threads = 1;
  job.simulation.time_step = 0;  // automatic
  job.seed = 11;
  return job;
}

struct PourTrace {
  double max_speed = 0;   // the largest speed of any body at any step of the pour (m/s)
  int releases = 0;       // batches released after the first
  bool clear = true;      // every batch went in drop_height a or more above the bed top
};

double speedOfFastest(const Simulation& sim) {
  double v = 0;
  for (int b = 0; b < sim.bodyCount(); ++b) v = std::max(v, sim.velocity(b).norm());
  return v;
}

// Run the pour to its end, watching every step.
PourTrace pour(VibratedPacking& p) {
  PourTrace trace;
  const Simulation& sim = p.simulation();
  const PourSettings& settings = p.job().pour;
  const double a = p.particleSize();
  auto extent = [&](int b) { return verticalExtent(sim.shape(sim.bodyShape(b)), sim.position(b), sim.orientation(b)); };
  while (p.phase() == Phase::Pour) {
    const int before = sim.bodyCount();
    (void)p.advance([&] {
      trace.max_speed = std::max(trace.max_speed, speedOfFastest(sim));
      return false;
    });
    if (sim.bodyCount() == before) continue;
    // A release ends its record: the new batch is as it went in, the bed as it was at the release.
    ++trace.releases;
    double bed_top = p.job().container.floor_z;
    for (int b = 0; b < before; ++b) bed_top = std::max(bed_top, extent(b).high);
    for (int b = before; b < sim.bodyCount(); ++b) {
      const VerticalExtent e = extent(b);
      if (e.low < bed_top + settings.drop_height * a - 1e-12) trace.clear = false;
    }
  }
  return trace;
}

TEST(BatchPour, EveryParticleGoesInClearOfTheBed) {
  VibratedPacking p(pourJob(40, PourMethod::Batches));
  EXPECT_EQ(p.batchSize(), 8);  // 0.25 of a 4a x 4a x 2a layer
  EXPECT_EQ(p.batchCount(), 5);
  EXPECT_EQ(p.simulation().bodyCount(), 8);
  const PourTrace trace = pour(p);
  EXPECT_EQ(p.simulation().bodyCount(), 40);
  EXPECT_EQ(trace.releases, 4);
  EXPECT_TRUE(trace.clear);
  EXPECT_EQ(p.protocolState().batches_released, 5);
  EXPECT_FALSE(p.protocolState().settle_timed_out);
}

TEST(BatchPour, ImpactSpeedIsBoundedByOneBatchFallWhileTheColumnsGrowsSlow) {
  // A batch's lowest points lie drop_height to drop_height + batch_height above the bed top (the highest
  // particle's top). A body may land lower than that top, beside the particle that stands highest: by the
  // depth of the bed's surface relief, two to three particle sizes in a loose bed of cubes (a cube standing on
  // an edge or a corner on top of others; the fastest body of these pours fell 1.9 a further than drop_height +
  // batch_height). Contacts only dissipate,
  // so no body moves much faster than the free fall from drop_height + batch_height + 3 a, whatever the count;
  // the column's 64 cubes fall from 20 a.
  const PourSettings settings;
  const double g = 9.81;
  const double bound = std::sqrt(2 * g * (batchFallHeight(settings) + 3) * kEdge);
  double column[2] = {0, 0};
  int k = 0;
  for (int count : {16, 64}) {
    VibratedPacking batches(pourJob(count, PourMethod::Batches));
    const double batch_speed = pour(batches).max_speed;
    VibratedPacking single(pourJob(count, PourMethod::Column));
    column[k++] = pour(single).max_speed;
    std::printf("  %d cubes: largest speed %.3f m/s in batches (bound %.3f), %.3f m/s in a column\n", count,
                batch_speed, bound, column[k - 1]);
    EXPECT_LE(batch_speed, bound) << count << " cubes";
    EXPECT_GT(batch_speed, 0.5 * bound) << count << " cubes: they do fall";
  }
  // The column of 64 is four times as tall as that of 16: its bodies land about twice as fast, past the bound.
  EXPECT_GT(column[1], 1.5 * column[0]);
  EXPECT_GT(column[1], bound);
}

TEST(BatchPour, TimeStepDoesNotGrowWithTheCount) {
  const double small = VibratedPacking(pourJob(16, PourMethod::Batches)).job().simulation.time_step;
  const double large = VibratedPacking(pourJob(400, PourMethod::Batches)).job().simulation.time_step;
  EXPECT_EQ(small, large);
  // The column's does: its fall grows with the count (this is what the test would catch).
  const double column_small = VibratedPacking(pourJob(16, PourMethod::Column)).job().simulation.time_step;
  const double column_large = VibratedPacking(pourJob(400, PourMethod::Column)).job().simulation.time_step;
  EXPECT_LT(column_large, column_small);
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// Bit patterns of every body's pose and velocity.
std::vector<std::uint64_t> stateBits(const Simulation& sim) {
  std::vector<std::uint64_t> out;
  const Simulation::DynamicState d = sim.dynamicState();
  for (int b = 0; b < sim.bodyCount(); ++b)
    for (double x : {d.x[b].x(), d.x[b].y(), d.x[b].z(), d.v[b].x(), d.v[b].y(), d.v[b].z(), d.q[b].w(), d.q[b].x(),
                     d.q[b].y(), d.q[b].z(), d.L_body[b].x(), d.L_body[b].y(), d.L_body[b].z()})
      out.push_back(bits(x));
  return out;
}

// 144 cubes in batches of 17 over a 6a x 6a periodic floor: past 128 bodies the step runs on both threads.
PackingJob threadedJob(int threads) {
  PackingJob job = pourJob(144, PourMethod::Batches, 6 * kEdge);
  job.container.type = ContainerSpec::Type::Periodic;
  job.simulation.threads = threads;
  return job;
}

TEST(BatchPour, OneAndTwoThreadsAgreeBitForBitSlow) {
  VibratedPacking one(threadedJob(1)), two(threadedJob(2));
  ASSERT_EQ(one.batchCount(), 9);
  pour(one);
  pour(two);
  EXPECT_EQ(one.simulation().stepCount(), two.simulation().stepCount());
  EXPECT_EQ(one.simulation().bodyCount(), 144);
  EXPECT_TRUE(stateBits(one.simulation()) == stateBits(two.simulation()));
}

TEST(BatchPour, StoppedMidWayResumesBitForBit) {
  const PackingJob job = pourJob(40, PourMethod::Batches);
  VibratedPacking original(job);
  // Stop between two records, once three batches are in.
  while (original.protocolState().batches_released < 3) (void)original.advance();
  for (int i = 0; i < 2; ++i) (void)original.advance();
  long steps = 0;
  EXPECT_FALSE(original.advance([&] { return ++steps > 37; }).has_value());
  ASSERT_EQ(original.phase(), Phase::Pour);
  const ProtocolState protocol = original.protocolState();
  ASSERT_GT(protocol.steps_since_record, 0);
  VibratedPacking resumed(job);
  resumed.restore(protocol, original.simulation().dynamicState());
  EXPECT_EQ(resumed.simulation().bodyCount(), original.simulation().bodyCount());
  pour(original);
  pour(resumed);
  EXPECT_EQ(resumed.simulation().stepCount(), original.simulation().stepCount());
  EXPECT_EQ(resumed.simulation().bodyCount(), 40);
  EXPECT_TRUE(stateBits(resumed.simulation()) == stateBits(original.simulation()));
  // A checkpoint with more batches than the job has is refused.
  ProtocolState wrong = protocol;
  wrong.batches_released = 6;
  VibratedPacking other(job);
  EXPECT_THROW(other.restore(wrong, original.simulation().dynamicState()), std::invalid_argument);
}

}  // namespace
}  // namespace cubepack
