// The cubepack executable, run as a user runs it: exit codes, messages naming the field, the output files,
// and reproducibility across thread counts.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cubepack/jobs/explicit_job_runner.hpp"

#include "cli_support.hpp"
#include "support/temp_folder.hpp"

namespace {

using namespace cli_support;
namespace fs = std::filesystem;
using nlohmann::json;

class Cli : public test_support::TempFolderTest {
 protected:
  /// Run `cubepack ARGS` in the test's folder, with `environment` ("NAME=value ...") set.
  Outcome cubepack(const std::string& args, const std::string& environment = "") {
    return runIn(dir_, CUBEPACK_BINARY, args, environment);
  }

  fs::path writeText(const std::string& name, const std::string& text) {
    const auto path = dir_ / name;
    std::ofstream(path) << text;
    return path;
  }
  fs::path write(const std::string& name, const json& job) { return writeText(name, job.dump(2)); }
};

json sphere(double radius) { return {{"type", "sphere"}, {"radius", radius}}; }

/// Two spheres of 5 mm head-on, 100 steps of 10 us, a record every 30 steps.
json headOnJob() {
  return {{"name", "head-on"},
          {"gravity", {0, 0, 0}},
          {"time_step", 1e-5},
          {"duration", 1e-3},
          {"record", {{"every_steps", 30}}},
          {"bodies",
           {{{"shape", sphere(0.005)}, {"position", {-0.0051, 0, 0}}, {"velocity", {1, 0, 0}}},
            {{"shape", sphere(0.005)}, {"position", {0.0051, 0, 0}}, {"velocity", {-1, 0, 0}}}}}};
}

/// 30 tilted cubes of 10 mm on a lattice, falling into a box of five plane walls: many contacts.
json cubesInABoxJob() {
  json bodies = json::array();
  for (int k = 0; bodies.size() < 30; ++k) {
    const int i = k % 3, j = (k / 3) % 3, layer = k / 9;
    // A rotation about a varying axis (normalised on input) by a varying angle.
    const double half_angle = 0.2 + 0.185 * k, s = std::sin(half_angle);
    const json orientation = {std::cos(half_angle), s * std::sin(1.3 * k), s * std::cos(0.7 * k),
                              s * (0.5 + 0.3 * std::sin(k))};
    bodies.push_back(json{{"shape", {{"type", "cube"}, {"side", 0.01}}},
                          {"position", {-0.018 + 0.018 * i, -0.018 + 0.018 * j, 0.01 + 0.018 * layer}},
                          {"orientation", orientation},
                          {"velocity", {0.05 * std::sin(k), 0.05 * std::cos(k), -0.5}}});
  }
  json walls = json::array();
  const double half_width = 0.03;
  walls.push_back({{"point", {0, 0, 0}}, {"normal", {0, 0, 1}}});
  for (int axis = 0; axis < 2; ++axis) {
    for (const double side : {-1.0, 1.0}) {
      json point = {0, 0, 0}, normal = {0, 0, 0};
      point[axis] = side * half_width;
      normal[axis] = -side;
      walls.push_back({{"point", point}, {"normal", normal}});
    }
  }
  return {{"name", "box"}, {"duration", 0.06}, {"record", {{"every_steps", 50}}}, {"bodies", bodies}, {"walls", walls}};
}

TEST_F(Cli, HelpDocumentsEverySubcommandAndOption) {
  const auto top = cubepack("--help");
  EXPECT_EQ(top.code, 0);
  for (const char* word : {"run", "validate", "--version", "--help"}) EXPECT_NE(top.out.find(word), std::string::npos) << word;
  const auto run = cubepack("run --help");
  EXPECT_EQ(run.code, 0);
  for (const char* word : {"--out", "--threads", "job"}) EXPECT_NE(run.out.find(word), std::string::npos) << word;
  EXPECT_EQ(cubepack("validate --help").code, 0);
}

TEST_F(Cli, VersionIsPrinted) {
  const auto o = cubepack("--version");
  EXPECT_EQ(o.code, 0);
  EXPECT_EQ(o.out.rfind("cubepack ", 0), 0u) << o.out;
}

TEST_F(Cli, BadCommandLineExits2) {
  EXPECT_EQ(cubepack("").code, 2);
  EXPECT_EQ(cubepack("fly").code, 2);
  EXPECT_EQ(cubepack("run").code, 2);
  EXPECT_EQ(cubepack("run job.json --threads -3").code, 2);
}

TEST_F(Cli, ValidatePrintsTheFilledJob) {
  write("job.json", headOnJob());
  const auto o = cubepack("validate job.json");
  ASSERT_EQ(o.code, 0) << o.err;
  const json filled = json::parse(o.out);
  EXPECT_EQ(filled["time_step"], 1e-5);
  EXPECT_EQ(filled["material"]["density"], 2500.0);
  EXPECT_EQ(filled["record"]["every_steps"], 30);
  EXPECT_TRUE(filled["version"].is_string());
}

TEST_F(Cli, ValidateChoosesTheAutomaticTimeStep) {
  json job = headOnJob();
  job.erase("time_step");
  write("job.json", job);
  const auto o = cubepack("validate job.json");
  ASSERT_EQ(o.code, 0) << o.err;
  const json filled = json::parse(o.out);
  ASSERT_TRUE(filled["time_step"].is_number());
  EXPECT_GT(filled["time_step"].get<double>(), 0);
}

TEST_F(Cli, ValidateNamesTheBadFieldAndExits2) {
  json job = headOnJob();
  job["bodies"][1]["velocity"] = {1, 2};
  job["material"]["poisson_ratio"] = 0.7;
  write("job.json", job);
  const auto o = cubepack("validate job.json");
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.out, "");
  const auto errors = lines(o.err);
  EXPECT_EQ(errors, (std::vector<std::string>{"bodies[1].velocity: expected 3 finite numbers",
                                              "material.poisson_ratio: must lie in (-1, 0.5)"}));
}

TEST_F(Cli, SyntaxErrorNamesLineAndColumn) {
  writeText("job.json", "{\n  \"duration\": 0.1,\n  \"name\" \"x\"\n}\n");
  const auto o = cubepack("validate job.json");
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.err.rfind("line 3, column ", 0), 0u) << o.err;
}

TEST_F(Cli, MissingJobFileExits2) {
  const auto o = cubepack("run nowhere.json --out out");
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("nowhere.json"), std::string::npos) << o.err;
}

TEST_F(Cli, RunWritesJobAndTrajectory) {
  write("job.json", headOnJob());
  const auto o = cubepack("run job.json --out out --threads 1");
  ASSERT_EQ(o.code, 0) << o.err;
  const json written = json::parse(readText(dir_ / "out" / "job.json"));
  EXPECT_EQ(written["time_step"], 1e-5);
  EXPECT_EQ(written["threads"], 1);
  EXPECT_TRUE(written["version"].is_string());
  const auto rows = lines(readText(dir_ / "out" / "trajectory.csv"));
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows[0], "step,time,body,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,fc");
  // Records at steps 0, 30, 60, 90 and the last, 100; one row per body each.
  ASSERT_EQ(rows.size(), 1u + 2 * 5);
  const std::vector<std::string> steps{"0", "0", "30", "30", "60", "60", "90", "90", "100", "100"};
  for (std::size_t r = 1; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r].substr(0, rows[r].find(',')), steps[r - 1]) << rows[r];
    EXPECT_EQ(std::count(rows[r].begin(), rows[r].end(), ','), 16) << rows[r];
  }
  // The start exactly as given, in 17 significant digits.
  EXPECT_EQ(rows[1], "0,0,0,-0.0051000000000000004,0,0,1,0,0,0,1,0,0,0,0,0,0");
  EXPECT_EQ(rows[2], "0,0,1,0.0051000000000000004,0,0,1,0,0,0,-1,0,0,0,0,0,0");
}

TEST_F(Cli, WrittenJobReproducesTheRun) {
  json job = headOnJob();
  job.erase("time_step");  // "auto": job.json must carry the value chosen
  write("job.json", job);
  ASSERT_EQ(cubepack("run job.json --out first --threads 1").code, 0);
  const auto again = cubepack("run first/job.json --out second");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(readText(dir_ / "second" / "job.json"), readText(dir_ / "first" / "job.json"));
  EXPECT_EQ(readText(dir_ / "second" / "trajectory.csv"), readText(dir_ / "first" / "trajectory.csv"));
}

TEST_F(Cli, DefaultOutputFolderIsNamedAfterTheJobAndTime) {
  write("job.json", headOnJob());
  ASSERT_EQ(cubepack("run job.json --threads 1").code, 0);
  std::vector<fs::path> runs;
  for (const auto& entry : fs::directory_iterator(dir_ / "runs")) runs.push_back(entry.path());
  ASSERT_EQ(runs.size(), 1u);
  const std::string name = runs[0].filename().string();
  EXPECT_EQ(name.rfind("head-on-", 0), 0u) << name;
  EXPECT_EQ(name.size(), std::string("head-on-YYYYmmdd-HHMMSS").size()) << name;
  EXPECT_TRUE(fs::exists(runs[0] / "trajectory.csv"));
}

TEST_F(Cli, ThreadCountDoesNotChangeTheTrajectory) {
  write("job.json", cubesInABoxJob());
  const auto one = cubepack("run job.json --out one --threads 1");
  ASSERT_EQ(one.code, 0) << one.err;
  // Threads that sleep rather than spin at a barrier: with other tests sharing the cores, spinning threads
  // make this run some twenty times slower (the result is the same either way).
  const auto two = cubepack("run job.json --out two --threads 2", "OMP_WAIT_POLICY=passive");
  ASSERT_EQ(two.code, 0) << two.err;
  const std::string a = readText(dir_ / "one" / "trajectory.csv");
  const std::string b = readText(dir_ / "two" / "trajectory.csv");
  // Many contacts happened, so the parallel force sums were exercised.
  int touching = 0;
  const auto rows = lines(a);
  for (std::size_t r = 1; r < rows.size(); ++r) touching += std::stod(rows[r].substr(rows[r].rfind(',') + 1)) > 0;
  EXPECT_GT(touching, 500);
  EXPECT_TRUE(a == b) << "trajectory.csv differs between --threads 1 and --threads 2";
}

TEST_F(Cli, OverlappingBodiesAtTheStartExit2NamingBoth) {
  json job = headOnJob();
  job["bodies"][1]["position"] = {0.0039, 0, 0};  // 1 mm into the other sphere: 20 % of its radius
  write("job.json", job);
  const auto o = cubepack("run job.json --out out");
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.err, "bodies[0]: overlaps bodies[1] by 20% of the element radius at the start (tolerance 1%)\n");
  EXPECT_FALSE(fs::exists(dir_ / "out" / "trajectory.csv"));
}

TEST_F(Cli, BodyInsideAWallAtTheStartExits2NamingTheWall) {
  json job = headOnJob();
  job["walls"] = {{{"point", {0, 0, 0.004}}, {"normal", {0, 0, -1}}}};  // 1 mm into the top of both spheres
  const auto o = (write("job.json", job), cubepack("validate job.json"));
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("overlaps walls[0] by 20% of the element radius at the start (tolerance 1%)"), std::string::npos)
      << o.err;
}

TEST_F(Cli, StateThatBlowsUpExits1NamingStepAndBody) {
  // A stiff sphere squeezed between floor and ceiling with a time step a thousand times too large.
  const json job = {{"name", "blow-up"},
                    {"time_step", 1e-2},
                    {"duration", 1.0},
                    {"material", {{"youngs_modulus", 1e9}}},
                    {"initial_overlap_tolerance", 0.1},
                    {"bodies", {{{"shape", sphere(0.005)}, {"position", {0, 0, 0.0049}}}}},
                    {"walls", {{{"point", {0, 0, 0}}, {"normal", {0, 0, 1}}}, {{"point", {0, 0, 0.0101}}, {"normal", {0, 0, -1}}}}}};
  write("job.json", job);
  const auto o = cubepack("run job.json --out out --threads 1");
  EXPECT_EQ(o.code, 1);
  const auto errors = lines(o.err);
  ASSERT_FALSE(errors.empty());
  const std::string& message = errors.back();
  EXPECT_EQ(message.rfind("error: step ", 0), 0u) << message;
  EXPECT_NE(message.find(": body 0 has a non-finite"), std::string::npos) << message;
  // The records before the failure stay.
  EXPECT_GE(lines(readText(dir_ / "out" / "trajectory.csv")).size(), 2u);
}

TEST_F(Cli, ExampleJobsValidate) {
  for (const char* name : {"default.json", "impact.json", "cube_drop.json"}) {
    const auto o = cubepack("validate " + quoted(fs::path(CUBEPACK_SOURCE_DIR) / "examples" / name));
    EXPECT_EQ(o.code, 0) << name << ": " << o.err;
  }
}

// ---- the job runner, called directly ----

TEST(JobRunner, EqualShapesShareOneTemplate) {
  json job = headOnJob();
  job["bodies"].push_back({{"shape", {{"type", "cube"}, {"side", 0.01}}}, {"position", {0, 0.05, 0}}});
  job["bodies"].push_back({{"shape", {{"type", "cube"}, {"side", 0.01}}}, {"position", {0, 0.1, 0}}});
  const auto parse = cubepack::parseJobConfig(job);
  ASSERT_TRUE(parse.ok());
  auto prepared = cubepack::prepareExplicitJob(parse.config);
  ASSERT_TRUE(prepared.job) << cubepack::toString(prepared.errors.front());
  const auto& simulation = prepared.job->simulation;
  EXPECT_EQ(simulation.bodyShape(0), simulation.bodyShape(1));
  EXPECT_EQ(simulation.bodyShape(2), simulation.bodyShape(3));
  EXPECT_NE(simulation.bodyShape(0), simulation.bodyShape(2));
  EXPECT_EQ(prepared.job->steps, 100);
}

TEST(JobRunner, AutomaticTimeStepResolvesTheFallToTheFloor) {
  // One sphere 3 cm above a floor: it lands at sqrt(2 g h), h the gap under it.
  const json job = {{"duration", 0.1},
                    {"bodies", {{{"shape", sphere(0.005)}, {"position", {0, 0, 0.03}}}}},
                    {"walls", {{{"point", {0, 0, 0}}, {"normal", {0, 0, 1}}}}}};
  const auto parse = cubepack::parseJobConfig(job);
  ASSERT_TRUE(parse.ok());
  EXPECT_DOUBLE_EQ(cubepack::expectedMaxSpeed(parse.config.explicitBodies(), {0.005}), std::sqrt(2 * 9.81 * 0.025));
  auto prepared = cubepack::prepareExplicitJob(parse.config);
  ASSERT_TRUE(prepared.job);
  const auto& shape = prepared.job->simulation.shape(0);
  EXPECT_EQ(prepared.job->config.simulation().time_step,
            cubepack::autoTimeStep({shape}, parse.config.simulation().material, parse.config.simulation().wall_material,
                                   std::sqrt(2 * 9.81 * 0.025)));
  // Without gravity and at rest, the floor of 0.1 m/s.
  json still = job;
  still["gravity"] = {0, 0, 0};
  EXPECT_EQ(cubepack::expectedMaxSpeed(cubepack::parseJobConfig(still).config.explicitBodies(), {0.005}), 0.1);
}

}  // namespace
