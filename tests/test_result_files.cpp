// The job's output files: checkpoint.h5 restores a run bit for bit, result.h5 gives back the snapshot and the
// series (and h5py can read it), series.csv is exact, summary.json has its fields and no NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "cubepack/io/checkpoint_file.hpp"
#include "cubepack/io/result_file.hpp"
#include "cubepack/io/series_csv.hpp"
#include "cubepack/jobs/summary_json.hpp"
#include "cubepack/vibrated_packing.hpp"
#include "support/temp_folder.hpp"

namespace cubepack {
namespace {

namespace fs = std::filesystem;

constexpr double kA = 0.01;  // cube edge (m)

/// 20 cubes poured into a 4a x 4a box; the pour is cut short so that a short run reaches the vibration.
PackingJob smallJob() {
  PackingJob job;
  job.particle.type = ShapeSpec::Type::Cube;
  job.particle.sides = Vec3(kA, kA, kA);
  job.particle.spheres_per_edge = 3;
  job.count = 20;
  job.container.type = ContainerSpec::Type::Box;
  job.container.width = 4 * kA;
  job.container.depth = 4 * kA;
  job.pour.drop_speed = 0.5;
  job.pour.settle.min_time = 0.01;
  job.pour.settle.max_time = 0.05;
  job.vibration.frequency = 50;
  job.vibration.gamma = 2;
  job.vibration.amplitude = 2 * 9.81 / std::pow(2 * kPi * 50, 2);
  job.vibration.cycles = 2;
  job.simulation.time_step = 1e-5;
  job.simulation.threads = 1;
  job.progress_every = 200;
  job.probe_samples = 2000;
  job.seed = 7;
  return job;
}

constexpr const char* kJobJson = R"({"name":"small","particle":{"type":"cube","a":0.01},"count":20})";

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <class T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool sameBits(const Vec3& a, const Vec3& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0; }
bool sameBits(const Quat& a, const Quat& b) {
  return std::memcmp(a.coeffs().data(), b.coeffs().data(), sizeof(double) * 4) == 0;
}

void expectSameDynamics(const Simulation::DynamicState& a, const Simulation::DynamicState& b) {
  EXPECT_TRUE(sameBits(a.time, b.time));
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.stats.neighbor_rebuilds, b.stats.neighbor_rebuilds);
  EXPECT_EQ(a.stats.pair_count, b.stats.pair_count);
  EXPECT_TRUE(sameBits(a.stats.max_overlap, b.stats.max_overlap));
  EXPECT_TRUE(sameBits(a.x, b.x));
  EXPECT_TRUE(sameBits(a.v, b.v));
  EXPECT_TRUE(sameBits(a.L_body, b.L_body));
  EXPECT_TRUE(sameBits(a.F, b.F));
  EXPECT_TRUE(sameBits(a.T, b.T));
  EXPECT_TRUE(sameBits(a.F_contact, b.F_contact));
  EXPECT_TRUE(sameBits(a.q, b.q));
  EXPECT_EQ(a.pair_sphere_i, b.pair_sphere_i);
  EXPECT_EQ(a.pair_sphere_j, b.pair_sphere_j);
  EXPECT_TRUE(sameBits(a.pair_history, b.pair_history));
  EXPECT_EQ(a.wall_sphere, b.wall_sphere);
  EXPECT_EQ(a.wall_index, b.wall_index);
  EXPECT_TRUE(sameBits(a.wall_history, b.wall_history));
  EXPECT_EQ(a.forces_current, b.forces_current);
}

void expectSameRecord(const ProgressRecord& a, const ProgressRecord& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_TRUE(sameBits(a.time, b.time));
  EXPECT_EQ(a.phase, b.phase);
  for (auto [x, y] : {std::pair{a.density, b.density}, {a.density_error, b.density_error}, {a.mean_cn, b.mean_cn},
                      {a.kinetic_energy, b.kinetic_energy}, {a.bed_height, b.bed_height}}) {
    if (std::isnan(x)) {
      EXPECT_TRUE(std::isnan(y));
    } else {
      EXPECT_TRUE(sameBits(x, y)) << x << " vs " << y;
    }
  }
  EXPECT_TRUE(sameBits(a.container_displacement, b.container_displacement));
}

void expectSameTemplate(const ShapeTemplate& a, const ShapeTemplate& b) {
  EXPECT_EQ(a.spec.type, b.spec.type);
  EXPECT_TRUE(sameBits(a.spec.radius, b.spec.radius));
  EXPECT_TRUE(sameBits(a.spec.sides, b.spec.sides));
  EXPECT_EQ(a.spec.spheres_per_edge, b.spec.spheres_per_edge);
  EXPECT_TRUE(sameBits(a.spec.sphere_radius, b.spec.sphere_radius));
  EXPECT_TRUE(sameBits(a.spec.centres, b.spec.centres));
  EXPECT_TRUE(sameBits(a.spec.radii, b.spec.radii));
  EXPECT_TRUE(sameBits(a.centres, b.centres));
  EXPECT_TRUE(sameBits(a.radii, b.radii));
  EXPECT_EQ(a.surface, b.surface);
  EXPECT_TRUE(sameBits(a.mass, b.mass));
  EXPECT_TRUE(sameBits(a.inertia, b.inertia));
  EXPECT_TRUE(sameBits(a.shape_to_principal, b.shape_to_principal));
  EXPECT_TRUE(sameBits(a.shape_centre, b.shape_centre));
  EXPECT_TRUE(sameBits(a.mass_properties.volume, b.mass_properties.volume));
  EXPECT_TRUE(sameBits(a.mass_properties.volume_error, b.mass_properties.volume_error));
  EXPECT_TRUE(sameBits(a.mass_properties.centre, b.mass_properties.centre));
  EXPECT_EQ(std::memcmp(a.mass_properties.inertia_per_density.data(), b.mass_properties.inertia_per_density.data(),
                        9 * sizeof(double)),
            0);
  EXPECT_TRUE(sameBits(a.mass_properties.inertia_error, b.mass_properties.inertia_error));
  EXPECT_TRUE(sameBits(a.bounding_radius, b.bounding_radius));
  EXPECT_TRUE(sameBits(a.min_radius, b.min_radius));
  EXPECT_EQ(a.surfaceCount(), b.surfaceCount());
}

void expectSameSnapshot(const Snapshot& a, const Snapshot& b) {
  EXPECT_TRUE(sameBits(a.time, b.time));
  ASSERT_EQ(a.shapes.size(), b.shapes.size());
  for (std::size_t k = 0; k < a.shapes.size(); ++k) expectSameTemplate(a.shapes[k], b.shapes[k]);
  EXPECT_EQ(a.shape, b.shape);
  EXPECT_TRUE(sameBits(a.position, b.position));
  EXPECT_TRUE(sameBits(a.orientation, b.orientation));
  EXPECT_TRUE(sameBits(a.velocity, b.velocity));
  EXPECT_TRUE(sameBits(a.angular_velocity, b.angular_velocity));
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t k = 0; k < a.contacts.size(); ++k) {
    const ContactRecord& p = a.contacts[k];
    const ContactRecord& q = b.contacts[k];
    EXPECT_EQ(p.body_i, q.body_i);
    EXPECT_EQ(p.body_j, q.body_j);
    EXPECT_EQ(p.sphere_i, q.sphere_i);
    EXPECT_EQ(p.sphere_j, q.sphere_j);
    EXPECT_TRUE(sameBits(p.point, q.point));
    EXPECT_TRUE(sameBits(p.normal, q.normal));
    EXPECT_TRUE(sameBits(p.force, q.force));
    EXPECT_TRUE(sameBits(p.overlap, q.overlap));
  }
  EXPECT_EQ(a.container.type, b.container.type);
  EXPECT_TRUE(sameBits(a.container.width, b.container.width));
  EXPECT_TRUE(sameBits(a.container.depth, b.container.depth));
  EXPECT_TRUE(sameBits(a.container.diameter, b.container.diameter));
  EXPECT_TRUE(sameBits(a.container.floor_z, b.container.floor_z));
  EXPECT_TRUE(sameBits(a.container_offset, b.container_offset));
}

analysis::AnalysisSettings lightAnalysis() {
  analysis::AnalysisSettings settings;
  settings.density.samples = 5000;
  settings.threads = 1;
  // The bed is little more than one layer deep: measure all of it, so that the densities are numbers.
  settings.region.side_inset = 0;
  settings.region.floor_inset = 0;
  settings.region.top_inset = 0;
  return settings;
}

/// One run shared by the tests: poured, checkpointed once the bed is in contact and vibrating, run on.
struct PackingRun {
  static constexpr int kAdvancesBeforeCheckpoint = 30;  // 6000 steps: the pour ends at 5000
  static constexpr int kAdvancesAfter = 8;
  std::vector<ProgressRecord> series;
  Checkpoint checkpoint;
  analysis::PackingAnalysis loose;
  Simulation::DynamicState end;  // after kAdvancesAfter more
  Snapshot end_snapshot;
  analysis::PackingAnalysis final_packing;
};

const PackingRun& sharedRun() {
  static const PackingRun run = [] {
    PackingRun r;
    VibratedPacking packing(smallJob());
    r.series.push_back(packing.probe());
    for (int k = 0; k < PackingRun::kAdvancesBeforeCheckpoint; ++k) {
      r.series.push_back(packing.advance());
      if (r.series.back().phase == Phase::Vibrate && r.series[r.series.size() - 2].phase == Phase::Pour)
        r.loose = packing.analyze(lightAnalysis());
    }
    r.checkpoint = {kJobJson, packing.protocolState(), packing.simulation().dynamicState(), r.series,
                    R"({"wall_time_s":1.5})"};
    for (int k = 0; k < PackingRun::kAdvancesAfter; ++k) r.series.push_back(packing.advance());
    r.end = packing.simulation().dynamicState();
    r.end_snapshot = packing.snapshot();
    r.final_packing = packing.analyze(lightAnalysis());
    return r;
  }();
  return run;
}

TEST(CheckpointFile, RoundTripIsBitwiseExact) {
  const test_support::TempFolder dir;
  const PackingRun& run = sharedRun();
  Checkpoint original = run.checkpoint;
  original.protocol.batches_released = 3;  // as a pour in batches leaves it (the run's own is a column)
  original.protocol.batch_release_time = 0.1234;
  // The state is worth checkpointing: vibrating, with bodies touching each other and the walls.
  ASSERT_EQ(original.protocol.phase, Phase::Vibrate);
  ASSERT_FALSE(original.dynamics.pair_history.empty());
  ASSERT_FALSE(original.dynamics.wall_history.empty());

  const fs::path path = dir / "checkpoint.h5";
  writeCheckpoint(path, original);
  EXPECT_FALSE(fs::exists(fs::path(path.string() + ".tmp")));
  const Checkpoint read = readCheckpoint(path);

  EXPECT_EQ(read.job_json, original.job_json);
  EXPECT_EQ(read.runner_state, original.runner_state);
  EXPECT_EQ(read.protocol.phase, original.protocol.phase);
  EXPECT_TRUE(sameBits(read.protocol.phase_start, original.protocol.phase_start));
  EXPECT_TRUE(sameBits(read.protocol.vibration_start, original.protocol.vibration_start));
  EXPECT_TRUE(sameBits(read.protocol.vibration_end, original.protocol.vibration_end));
  EXPECT_EQ(read.protocol.settle_timed_out, original.protocol.settle_timed_out);
  EXPECT_EQ(read.protocol.batches_released, original.protocol.batches_released);
  EXPECT_TRUE(sameBits(read.protocol.batch_release_time, original.protocol.batch_release_time));
  expectSameDynamics(read.dynamics, original.dynamics);
  ASSERT_EQ(read.series.size(), original.series.size());
  for (std::size_t k = 0; k < read.series.size(); ++k) expectSameRecord(read.series[k], original.series[k]);

  // Writing again replaces the file atomically.
  writeCheckpoint(path, read);
  expectSameDynamics(readCheckpoint(path).dynamics, original.dynamics);
}

TEST(CheckpointFile, RestoredRunContinuesBitForBit) {
  const test_support::TempFolder dir;
  const PackingRun& run = sharedRun();
  const fs::path path = dir / "checkpoint_restore.h5";
  writeCheckpoint(path, run.checkpoint);
  const Checkpoint read = readCheckpoint(path);

  VibratedPacking restored(smallJob());
  restored.restore(read.protocol, read.dynamics);
  for (int k = 0; k < PackingRun::kAdvancesAfter; ++k) restored.advance();
  const Simulation::DynamicState end = restored.simulation().dynamicState();
  EXPECT_GT(end.step, read.dynamics.step);
  EXPECT_TRUE(sameBits(end.x, run.end.x));
  EXPECT_TRUE(sameBits(end.q, run.end.q));
  EXPECT_TRUE(sameBits(end.v, run.end.v));
  EXPECT_TRUE(sameBits(end.L_body, run.end.L_body));
  expectSameDynamics(end, run.end);
}

TEST(CheckpointFile, EmptyStateRoundTrips) {
  const test_support::TempFolder dir;
  Checkpoint empty;  // no bodies, no contacts, no records, empty strings
  const fs::path path = dir / "checkpoint_empty.h5";
  writeCheckpoint(path, empty);
  const Checkpoint read = readCheckpoint(path);
  expectSameDynamics(read.dynamics, empty.dynamics);
  EXPECT_TRUE(read.series.empty());
  EXPECT_EQ(read.job_json, "");
  EXPECT_EQ(read.runner_state, "");
}

TEST(CheckpointFile, MissingOrCorruptFileIsAClearError) {
  const test_support::TempFolder dir;
  const fs::path missing = dir / "no_such_checkpoint.h5";
  fs::remove(missing);
  try {
    (void)readCheckpoint(missing);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }

  const fs::path garbage = dir / "garbage_checkpoint.h5";
  std::ofstream(garbage) << "not hdf5 at all";
  EXPECT_THROW((void)readCheckpoint(garbage), std::runtime_error);

  // A truncated checkpoint (as a kill mid-write would leave without the atomic rename).
  const fs::path whole = dir / "whole_checkpoint.h5";
  writeCheckpoint(whole, sharedRun().checkpoint);
  const fs::path truncated = dir / "truncated_checkpoint.h5";
  fs::copy_file(whole, truncated, fs::copy_options::overwrite_existing);
  fs::resize_file(truncated, fs::file_size(whole) / 2);
  try {
    (void)readCheckpoint(truncated);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(truncated.string()), std::string::npos) << e.what();
  }

  // A result file is not a checkpoint.
  const fs::path result = dir / "not_a_checkpoint.h5";
  writeResultFile(result, {kJobJson, "", sharedRun().end_snapshot, {}, {}});
  try {
    (void)readCheckpoint(result);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not a checkpoint"), std::string::npos) << e.what();
  }
}

TEST(ResultFile, RoundTripGivesTheSnapshotAndSeries) {
  const test_support::TempFolder dir;
  const PackingRun& run = sharedRun();
  const fs::path path = dir / "result.h5";
  ResultFile result{kJobJson, "", run.end_snapshot, run.series, run.checkpoint};
  writeResultFile(path, result, {run.final_packing, run.loose});

  const ResultFile read = readResultFile(path);
  EXPECT_EQ(read.job_json, kJobJson);
  EXPECT_FALSE(read.version.empty());
  expectSameSnapshot(read.snapshot, run.end_snapshot);
  ASSERT_EQ(read.series.size(), run.series.size());
  for (std::size_t k = 0; k < read.series.size(); ++k) expectSameRecord(read.series[k], run.series[k]);
  ASSERT_TRUE(read.checkpoint.has_value());
  expectSameDynamics(read.checkpoint->dynamics, run.checkpoint.dynamics);

  // The analysis recomputed from the file is the analysis of the run.
  const analysis::PackingAnalysis again = analysis::analyzePacking(read.snapshot, lightAnalysis());
  EXPECT_TRUE(sameBits(again.density.solid, run.final_packing.density.solid));
  EXPECT_EQ(again.coordination.per_body, run.final_packing.coordination.per_body);
  EXPECT_EQ(again.contact_types.counts, run.final_packing.contact_types.counts);
}

TEST(ResultFile, H5pyReadsIt) {
  const test_support::TempFolder dir;
  if (std::system("/usr/bin/python3 -c 'import h5py' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "/usr/bin/python3 has no h5py (scripts/setup.sh installs python3-h5py)";
  const PackingRun& run = sharedRun();
  const fs::path path = dir / "result_h5py.h5";
  writeResultFile(path, {kJobJson, "", run.end_snapshot, run.series, {}}, {run.final_packing, run.loose});

  const fs::path script = dir / "read_result.py";
  std::ofstream(script) << R"(import json, sys
import h5py
with h5py.File(sys.argv[1], "r") as f:
    assert f.attrs["format"] == "cubepack-result-1", f.attrs["format"]
    job = json.loads(f.attrs["job"])
    position = f["state/position"]
    print(position.shape[0], position.shape[1], position.attrs["units"], job["count"])
    print(f["state/orientation"].shape[1], f["shape/centres"].shape[0], f["shape"].attrs["mass_units"])
    print(f["series/time"].shape[0], f["series/container_displacement"].shape[1],
          " ".join(f["series/phase"].attrs["phase_names"]))
    print(f["analysis/final/coordination/per_body"].shape[0], f["analysis/loose/density/solid"].attrs["units"],
          f["analysis/final/rdf/r"].attrs["units"])
    missing = []
    f.visititems(lambda name, obj: missing.append(name)
                 if isinstance(obj, h5py.Dataset) and "units" not in obj.attrs else None)
    print("datasets without units:", len(missing), *missing)
)";
  const std::string command = "/usr/bin/python3 " + script.string() + " " + path.string() + " 2>&1";
  std::FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
  const int status = pclose(pipe);
  ASSERT_EQ(status, 0) << output;

  const std::size_t n = run.end_snapshot.shapes[0].radii.size();
  const std::string expected = "20 3 m 20\n4 " + std::to_string(n) + " kg\n" + std::to_string(run.series.size()) +
                               " 3 pour vibrate relax done\n20 - m\ndatasets without units: 0\n";
  EXPECT_EQ(output, expected);
}

TEST(ResultFile, MissingFileIsAClearError) {
  const test_support::TempFolder dir;
  const fs::path missing = dir / "no_such_result.h5";
  fs::remove(missing);
  try {
    (void)readResultFile(missing);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
}

TEST(SeriesCsv, RoundTripIsExact) {
  const test_support::TempFolder dir;
  std::vector<ProgressRecord> series = sharedRun().series;
  ProgressRecord awkward;
  awkward.step = 123456789012L;
  awkward.time = 1.0 / 3.0;
  awkward.phase = Phase::Done;
  awkward.density = std::numeric_limits<double>::quiet_NaN();  // an empty sampling region
  awkward.density_error = 4.9e-324;                           // the smallest subnormal
  awkward.mean_cn = -0.0;
  awkward.kinetic_energy = 1.7976931348623157e308;
  awkward.bed_height = 0.1 + 0.2;
  awkward.container_displacement = Vec3(-1e-300, 2.5e-17, std::nextafter(1.0, 2.0));
  series.push_back(awkward);

  const fs::path path = dir / "series.csv";
  writeSeriesCsv(path, series);
  const std::vector<ProgressRecord> read = readSeriesCsv(path);
  ASSERT_EQ(read.size(), series.size());
  for (std::size_t k = 0; k < read.size(); ++k) expectSameRecord(read[k], series[k]);

  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "step,time,phase,density,density_error,mean_cn,kinetic_energy,bed_height,container_dx,container_dy,"
            "container_dz");
}

TEST(SeriesCsv, AppendedRowsAreOnDiskAtOnce) {
  const test_support::TempFolder dir;
  const fs::path path = dir / "series_append.csv";
  SeriesCsvWriter writer(path);
  const std::vector<ProgressRecord>& series = sharedRun().series;
  writer.append(series[0]);
  writer.append(series[1]);
  // Read while the writer is still open: each row is flushed as it is written.
  const std::vector<ProgressRecord> read = readSeriesCsv(path);
  ASSERT_EQ(read.size(), 2u);
  expectSameRecord(read[1], series[1]);
  writer.close();
  EXPECT_EQ(writer.rows(), 2);
}

TEST(SummaryJson, HasTheFieldsAndNoNaN) {
  const PackingRun& run = sharedRun();
  PackingResult in;
  in.loose = run.loose;
  in.final_packing = run.final_packing;
  in.final_packing.coordination.mean_in_region = std::numeric_limits<double>::quiet_NaN();  // as for an empty region
  in.series = run.series;
  in.wall_time = 2.5;
  in.steps = run.end.step;
  const Throughput t = throughput(run.end_snapshot, in.steps, in.wall_time);
  in.element_sphere_steps_per_s = t.element_sphere_steps_per_s;
  in.body_steps_per_s = t.body_steps_per_s;
  in.max_overlap = run.end.stats.max_overlap;
  in.max_overlap_fraction_of_a = in.max_overlap / kA;
  in.time_step = 1e-5;
  in.settle_timed_out = true;

  // Every element sphere counts, the interior one of a 3 x 3 x 3 cube too.
  EXPECT_DOUBLE_EQ(t.element_sphere_steps_per_s, 20.0 * 27.0 * in.steps / in.wall_time);
  EXPECT_DOUBLE_EQ(t.body_steps_per_s, 20.0 * in.steps / in.wall_time);

  const nlohmann::json summary = summaryJson("small", in);
  for (const char* field : {"loose_density", "final_density", "density_gain", "coordination", "rdf", "order",
                            "contact_types", "bed_height", "max_overlap", "max_overlap_fraction_of_a", "wall_time_s",
                            "steps", "time_step", "element_sphere_steps_per_s", "body_steps_per_s",
                            "settle_timed_out", "units"}) {
    EXPECT_TRUE(summary.contains(field)) << field;
  }
  for (const char* density : {"loose_density", "final_density"}) {
    for (const char* field : {"solid", "solid_error", "hull", "hull_error", "sphere_union", "sphere_union_error", "whole_bed",
                              "samples"})
      EXPECT_TRUE(summary[density].contains(field)) << density << "." << field;
  }
  for (const char* field : {"mean_in_region", "mean", "histogram", "bodies_touching_walls"})
    EXPECT_TRUE(summary["coordination"].contains(field)) << field;
  for (const char* field : {"p4", "s2", "p4_all", "s2_all"}) EXPECT_TRUE(summary["order"].contains(field)) << field;
  for (const char* field : {"face_face", "edge_face", "vertex_face", "edge_edge", "other"})
    EXPECT_TRUE(summary["contact_types"].contains(field)) << field;
  EXPECT_TRUE(summary["coordination"]["mean_in_region"].is_null());
  ASSERT_TRUE(std::isfinite(run.final_packing.density.solid));
  ASSERT_TRUE(std::isfinite(run.loose.density.solid));
  EXPECT_EQ(summary["final_density"]["solid"].get<double>(), run.final_packing.density.solid);
  EXPECT_EQ(summary["density_gain"].get<double>(), run.final_packing.density.solid - run.loose.density.solid);
  EXPECT_EQ(summary["rdf"]["r"].size(), run.final_packing.rdf.r.size());
  EXPECT_EQ(summary["steps"].get<long>(), run.end.step);
  EXPECT_TRUE(summary["settle_timed_out"].get<bool>());
  EXPECT_EQ(summary["units"]["bed_height"], "m");

  const std::string text = summary.dump();
  EXPECT_EQ(text.find("NaN"), std::string::npos);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(text), summary);
}

}  // namespace
}  // namespace cubepack
