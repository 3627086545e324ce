// The cubepack executable with vibrated-packing jobs, run as a user runs it: the filled job from `validate`,
// bad inputs named by their field, the outputs of a run, `analyze`, and the three kinds of container.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cubepack/io/result_file.hpp"

#include "cli_support.hpp"
#include "support/temp_folder.hpp"

namespace {

using namespace cli_support;
namespace fs = std::filesystem;
using nlohmann::json;

bool contains(const std::string& text, const std::string& word) { return text.find(word) != std::string::npos; }

class PackingCli : public test_support::TempFolderTest {
 protected:
  /// Run `cubepack ARGS` in the test's folder.
  Outcome cubepack(const std::string& args) { return runIn(dir_, CUBEPACK_BINARY, args); }

  fs::path write(const std::string& name, const json& job) {
    const auto path = dir_ / name;
    std::ofstream(path) << job.dump(2);
    return path;
  }
};

/// A few cubes of 10 mm with 27 element spheres each, briefly vibrated: a run of a few seconds.
json smallJob(int count, int cycles) {
  return {{"threads", 1},
          {"particle", {{"count", count}, {"spheres_per_edge", 3}}},
          {"vibration", {{"cycles", cycles}}}};
}

/// The phases of series.csv, in order, each once.
std::vector<std::string> phasesOf(const std::string& series) {
  std::vector<std::string> phases;
  const auto rows = lines(series);
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto f = fields(rows[r]);
    if (f.size() > 2 && (phases.empty() || phases.back() != f[2])) phases.push_back(f[2]);
  }
  return phases;
}

TEST_F(PackingCli, ValidatePrintsTheFilledJobWithEverySection) {
  write("job.json", {{"name", "filled"}, {"particle", {{"count", 40}}}});
  const auto o = cubepack("validate job.json");
  ASSERT_EQ(o.code, 0) << o.err;
  // The cost, on stderr so that stdout stays the job.
  EXPECT_EQ(o.err.rfind("estimate: 40 particles, 2560 element spheres", 0), 0u) << o.err;
  const json j = json::parse(o.out);
  for (const char* key : {"particle", "container", "pour", "vibration", "relax", "output", "material", "wall_material",
                          "gravity", "time_step", "seed", "threads", "version"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_FALSE(j.contains("bodies"));
  EXPECT_FALSE(j.contains("duration"));
  // The engine's defaults (vibrated_packing.hpp, job_config.hpp).
  EXPECT_EQ(j["particle"], json::parse(R"({"count": 40, "shape": "cube", "side": 0.01, "spheres_per_edge": 4,
                                            "sphere_radius": 0.0016666666666666668})"));
  EXPECT_EQ(j["container"], json::parse(R"({"type": "box", "width": 0.1, "depth": 0.1, "floor_z": 0.0})"));
  EXPECT_EQ(j["pour"], json::parse(R"({"method": "column", "fill_fraction": 0.25, "floor_gap": 0.5, "drop_speed": 0.0,
                                        "drop_height": 2.0, "batch_height": 2.0, "batch_energy": 0.1,
                                        "batch_max_time": 1.0, "settle_energy": 1e-6, "min_time": 0.2,
                                        "max_time": 20.0})"));
  EXPECT_EQ(j["vibration"]["axis"], "z");
  EXPECT_EQ(j["vibration"]["frequency"], 50.0);
  EXPECT_EQ(j["vibration"]["gamma"], 2.0);
  EXPECT_EQ(j["vibration"]["cycles"], 100.0);
  EXPECT_EQ(j["relax"], json::parse(R"({"settle_energy": 1e-6, "min_time": 0.1, "max_time": 20.0})"));
  EXPECT_EQ(j["output"], json::parse(R"({"progress_every": 0, "checkpoint_every": 120.0, "probe_samples": 20000,
                                          "snapshots_every_cycles": 10,
                                          "png": {"color_by": "orientation", "cut": false, "hide_walls": false,
                                                  "width": 1280, "height": 960, "snapshots": false}})"));
  EXPECT_EQ(j["time_step"], "auto");
  EXPECT_EQ(j["gravity"], json::parse("[0.0, 0.0, -9.81]"));

  // The filled job is itself a job, and filling it again changes nothing.
  fs::rename(dir_ / "stdout", dir_ / "filled.json");
  const auto again = cubepack("validate filled.json");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(json::parse(again.out), j);
}

TEST_F(PackingCli, ValidateKeepsTheTwoOfAmplitudeFrequencyGammaGiven) {
  write("job.json", {{"vibration", {{"amplitude", 0.001}, {"frequency", 40}}}});
  const auto o = cubepack("validate job.json");
  ASSERT_EQ(o.code, 0) << o.err;
  const json v = json::parse(o.out)["vibration"];
  EXPECT_EQ(v["amplitude"], 0.001);
  EXPECT_EQ(v["frequency"], 40.0);
  EXPECT_FALSE(v.contains("gamma"));
}

TEST_F(PackingCli, BadPackingInputsExit2NamingTheField) {
  const json sphere_body = {{"shape", {{"type", "sphere"}, {"radius", 0.005}}}, {"position", {0, 0, 0.01}}};
  struct Case {
    json job;
    std::string error;
  };
  const std::vector<Case> cases{
      {{{"vibration", {{"amplitude", 0.001}, {"frequency", 50}, {"gamma", 2}}}},
       "vibration: give two of amplitude, frequency and gamma, not all three"},
      {{{"vibration", {{"gamma", -1}}}}, "vibration.gamma: must be > 0"},
      {{{"vibration", {{"cycles", 0}}}}, "vibration.cycles: must be > 0"},
      {{{"vibration", {{"frequency", 0.05}}}},
       "vibration.frequency: amplitude 199 m is more than 10 particle sizes (0.01 m)"},
      {{{"vibration", {{"amplitude", 2}, {"frequency", 50}}}},
       "vibration.amplitude: amplitude 2 m is more than 10 particle sizes (0.01 m)"},
      {{{"vibration", {{"cycles", 5}, {"duration", 1}}}}, "vibration.duration: give cycles or duration, not both"},
      {{{"vibration", {{"axis", "w"}}}}, R"(vibration.axis: expected one of "x", "y", "z", "xyz")"},
      {{{"vibration", {{"gamma", 2}, {"wobble", 1}}}}, "vibration.wobble: unknown field"},
      {{{"container", {{"width", 0.008}}}}, "container.width: must be more than twice the particle size"},
      {{{"container", {{"type", "cylinder"}, {"diameter", 0.015}}}},
       "container.diameter: must be more than twice the particle size"},
      {{{"container", {{"type", "sphere"}}}}, R"(container.type: expected one of "box", "cylinder", "periodic")"},
      {{{"container", {{"type", "cylinder"}, {"periodic_xy", true}}}},
       "container.periodic_xy: a cylinder cannot be periodic"},
      {{{"container", {{"periodic_xy", true}, {"width", 0.02}}}},
       "container.width: must be at least three particle sizes"},
      {{{"particle", {{"count", 0}}}}, "particle.count: must lie in [1, 200000]"},
      {{{"particle", {{"count", 10000000}}}}, "particle.count: must lie in [1, 200000]"},
      {{{"particle", {{"count", 2.5}}}}, "particle.count: expected an integer"},
      {{{"particle", {{"spheres_per_edge", 1}}}}, "particle.spheres_per_edge: must lie in [2, 20]"},
      {{{"pour", {{"fill_fraction", 0.9}}}}, "pour.fill_fraction: must lie in (0, 0.5]"},
      {{{"pour", {{"method", "rain"}}}}, R"(pour.method: expected "column" or "batches")"},
      {{{"pour", {{"drop_height", -1}}}},
       "pour.drop_height: must lie in [0, 1000] particle sizes (the gap between the bed top and a batch)"},
      {{{"pour", {{"batch_height", 0.5}}}},
       "pour.batch_height: must lie in [1, 1000] particle sizes (a batch's layer must hold a particle)"},
      {{{"pour", {{"batch_energy", 0}}}},
       "pour.batch_energy: must be > 0 (the kinetic energy per particle, in m g a, below which the next batch is "
       "released)"},
      {{{"pour", {{"batch_max_time", 0}}}}, "pour.batch_max_time: must be > 0 s (the longest wait between batches)"},
      {{{"relax", {{"min_time", 1}, {"max_time", 0.5}}}}, "relax.max_time: must be > 0 and >= min_time"},
      {{{"output", {{"probe_samples", 5}}}}, "output.probe_samples: must be >= 100"},
      {{{"output", {{"snapshots_every_cycles", -1}}}},
       "output.snapshots_every_cycles: must be >= 0 (0: only at the end of the pour and at the end)"},
      {{{"output", {{"png", {{"color_by", "speed"}}}}}}, R"(output.png.color_by: expected "orientation" or "cn")"},
      {{{"output", {{"png", {{"cut", 1}}}}}}, "output.png.cut: expected true or false"},
      {{{"output", {{"png", {{"width", 8}}}}}}, "output.png.width: must lie in 16 .. 16384 pixels"},
      {{{"output", {{"png", {{"colour", "cn"}}}}}}, "output.png.colour: unknown field"},
      {{{"gravity", {0, 0, 0}}}, "gravity: a pour needs gravity"},
      {{{"duration", 1}},
       "duration: for explicit-body jobs; a vibrated-packing job runs its phases (vibration.cycles)"},
      {{{"duration", 1}, {"bodies", {sphere_body}}, {"particle", {{"count", 3}}}},
       R"(particle: for vibrated-packing jobs; this job lists "bodies")"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    write("bad.json", cases[i].job);
    const auto o = cubepack("validate bad.json");
    EXPECT_EQ(o.code, 2) << cases[i].job.dump();
    EXPECT_EQ(o.out, "") << cases[i].job.dump();
    EXPECT_EQ(lines(o.err), std::vector<std::string>{cases[i].error}) << cases[i].job.dump();
    // `run` refuses it the same way, before writing anything.
    if (i % 5 == 0) {
      const auto r = cubepack("run bad.json --out out");
      EXPECT_EQ(r.code, 2) << cases[i].job.dump();
      EXPECT_EQ(lines(r.err), std::vector<std::string>{cases[i].error});
      EXPECT_FALSE(fs::exists(dir_ / "out" / "series.csv"));
    }
  }
}

// A minute and more under the sanitizers, where the server's
// tests run whole jobs through the same runner: Release only.
TEST_F(PackingCli, TinyRunWritesEveryOutputAndAnalyzeAgreesSlow) {
  // 120 cubes in a 6a x 6a box: a bed about 5a deep, so the sampling region (2a from the walls and floor, 2a
  // below the top) holds cubes.
  json job = smallJob(120, 5);
  job["name"] = "tiny";
  job["container"] = {{"width", 0.06}, {"depth", 0.06}};
  write("job.json", job);
  const auto o = cubepack("run job.json --out out");
  ASSERT_EQ(o.code, 0) << o.err;
  const fs::path out = dir_ / "out";

  // stdout names the headline numbers.
  for (const char* word : {"loose density", "final density", "mean CN", "P4"}) EXPECT_TRUE(contains(o.out, word)) << o.out;

  // job.json: the job as run, with the time step chosen.
  const json written = json::parse(readText(out / "job.json"));
  ASSERT_TRUE(written["time_step"].is_number()) << written["time_step"];
  EXPECT_GT(written["time_step"].get<double>(), 0);
  EXPECT_EQ(written["particle"]["count"], 120);
  EXPECT_EQ(written["name"], "tiny");

  // series.csv: a record at step 0, then the phases in order.
  const std::string series = readText(out / "series.csv");
  const auto rows = lines(series);
  ASSERT_GT(rows.size(), 10u);
  EXPECT_EQ(rows[0].rfind("step,time,phase,density,", 0), 0u) << rows[0];
  const auto header = fields(rows[0]);
  const auto first = fields(rows[1]);
  ASSERT_EQ(first.size(), header.size());
  EXPECT_EQ(first[0], "0");
  EXPECT_EQ(first[1], "0");
  EXPECT_EQ(phasesOf(series), (std::vector<std::string>{"pour", "vibrate", "relax", "done"}));
  long last_step = -1;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto f = fields(rows[r]);
    ASSERT_EQ(f.size(), header.size()) << rows[r];
    const long step = std::stol(f[0]);
    EXPECT_GT(step, last_step) << rows[r];
    last_step = step;
  }

  // summary.json.
  const json summary = json::parse(readText(out / "summary.json"));
  for (const char* key : {"loose_density", "final_density", "coordination", "order", "contact_types", "wall_time_s",
                          "element_sphere_steps_per_s"})
    EXPECT_TRUE(summary.contains(key)) << key;
  ASSERT_TRUE(summary["final_density"]["solid"].is_number()) << summary["final_density"];
  ASSERT_TRUE(summary["loose_density"]["solid"].is_number()) << summary["loose_density"];
  const double loose = summary["loose_density"]["solid"], final_density = summary["final_density"]["solid"];
  EXPECT_GT(loose, 0.4);
  EXPECT_LT(final_density, 0.85);
  // The three volumes nest: union of the element spheres inside their hull inside the cube.
  const json& f = summary["final_density"];
  EXPECT_GT(f["sphere_union"].get<double>(), 0);
  EXPECT_LT(f["sphere_union"].get<double>(), f["hull"].get<double>());
  EXPECT_LT(f["hull"].get<double>(), f["solid"].get<double>());
  EXPECT_GT(summary["coordination"]["mean_in_region"].get<double>(), 1);
  EXPECT_GT(summary["element_sphere_steps_per_s"].get<double>(), 0);
  EXPECT_GT(summary["wall_time_s"].get<double>(), 0);
  for (const char* type : {"face_face", "edge_face", "vertex_face", "edge_edge"})
    EXPECT_TRUE(summary["contact_types"][type].is_number_integer()) << type;
  char shown[64];
  std::snprintf(shown, sizeof shown, "final density %.4f", final_density);
  EXPECT_TRUE(contains(o.out, shown)) << o.out;

  // result.h5: the final state of every cube, and the series.
  const cubepack::ResultFile result = cubepack::readResultFile(out / "result.h5");
  EXPECT_EQ(result.snapshot.bodyCount(), 120);
  EXPECT_EQ(result.series.size(), rows.size() - 1);
  EXPECT_EQ(json::parse(result.job_json), written);
  EXPECT_TRUE(fs::exists(out / "loose.h5"));

  // analyze measures the same final density.
  const auto a = cubepack("analyze out/result.h5");
  ASSERT_EQ(a.code, 0) << a.err;
  const json report = json::parse(a.out);
  EXPECT_EQ(report["bodies"], 120);
  EXPECT_EQ(report["density"], summary["final_density"]);
  EXPECT_EQ(report["coordination"]["mean_in_region"], summary["coordination"]["mean_in_region"]);
  EXPECT_EQ(report["order"]["p4"], summary["order"]["p4"]);
}

TEST_F(PackingCli, AnalyzeOfAMissingFileExits1NamingIt) {
  const auto o = cubepack("analyze nowhere.h5");
  EXPECT_EQ(o.code, 1);
  EXPECT_TRUE(contains(o.err, "nowhere.h5")) << o.err;
}

TEST_F(PackingCli, CylinderJobRunsToTheEnd) {
  json job = smallJob(20, 1);
  job["particle"]["spheres_per_edge"] = 2;  // coarse cubes: any bed will do
  job["container"] = {{"type", "cylinder"}, {"diameter", 0.05}};
  write("job.json", job);
  const auto o = cubepack("run job.json --out out");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(phasesOf(readText(dir_ / "out" / "series.csv")),
            (std::vector<std::string>{"pour", "vibrate", "relax", "done"}));
  const cubepack::ResultFile result = cubepack::readResultFile(dir_ / "out" / "result.h5");
  ASSERT_EQ(result.snapshot.bodyCount(), 20);
  // Every cube stays inside the cylinder (its centre at least a/2 from the wall, less a little overlap).
  for (const auto& x : result.snapshot.position) {
    EXPECT_LT(std::hypot(x.x(), x.y()), 0.025 - 0.0045) << x.transpose();
    EXPECT_GT(x.z(), 0.0045) << x.transpose();
  }
  EXPECT_TRUE(json::parse(readText(dir_ / "out" / "summary.json"))["final_density"].is_object());
}

TEST_F(PackingCli, PeriodicJobRunsToTheEnd) {
  json job = smallJob(20, 1);
  job["particle"]["spheres_per_edge"] = 2;
  job["container"] = {{"type", "periodic"}, {"width", 0.05}, {"depth", 0.05}};
  write("job.json", job);
  const auto o = cubepack("run job.json --out out");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(phasesOf(readText(dir_ / "out" / "series.csv")),
            (std::vector<std::string>{"pour", "vibrate", "relax", "done"}));
  const cubepack::ResultFile result = cubepack::readResultFile(dir_ / "out" / "result.h5");
  ASSERT_EQ(result.snapshot.bodyCount(), 20);
  for (const auto& x : result.snapshot.position) EXPECT_GT(x.z(), 0.0045) << x.transpose();
  EXPECT_EQ(json::parse(readText(dir_ / "out" / "job.json"))["container"]["type"], "periodic");
}

TEST_F(PackingCli, ExampleJobsAreVibratedPackingJobs) {
  const fs::path examples = fs::path(CUBEPACK_SOURCE_DIR) / "examples";
  for (const char* name : {"default.json", "paper.json"}) {
    const auto o = cubepack("validate " + quoted(examples / name));
    ASSERT_EQ(o.code, 0) << name << ": " << o.err;
    const json j = json::parse(o.out);
    EXPECT_TRUE(j.contains("vibration")) << name;
    EXPECT_FALSE(j.contains("bodies")) << name;
  }
  const json default_job = json::parse(readText(examples / "default.json"));
  EXPECT_GE(default_job["particle"]["count"].get<int>(), 300);
  const json paper = json::parse(readText(examples / "paper.json"));
  EXPECT_GE(paper["particle"]["count"].get<int>(), 2000);
}

}  // namespace
