// Reading job files: defaults filled in, values checked with the field to blame, and job.json written back
// so that reading it again gives the same job.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "cubepack/jobs/default_job.hpp"
#include "cubepack/jobs/job_config.hpp"

namespace cubepack {
namespace {

using nlohmann::json;

/// A valid job with four bodies of every shape type, well apart, and one wall.
json baseJob() {
  return json::parse(R"({
    "duration": 0.01,
    "bodies": [
      { "shape": { "type": "sphere", "radius": 0.005 }, "position": [0, 0, 0.01] },
      { "shape": { "type": "cube", "side": 0.01 }, "position": [0.05, 0, 0.01] },
      { "shape": { "type": "cuboid", "sides": [0.01, 0.02, 0.03] }, "position": [0.1, 0, 0.02] },
      { "shape": { "type": "spheres", "spheres": [[0, 0, 0, 0.004], [0.005, 0, 0, 0.004]] }, "position": [0.15, 0, 0.01] }
    ],
    "walls": [ { "type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1] } ]
  })");
}

TEST(JobConfig, MinimalJobGetsEveryDefault) {
  const auto parse = parseJobConfig(json::parse(R"({
    "duration": 0.5,
    "bodies": [ { "shape": { "type": "sphere", "radius": 0.005 }, "position": [0, 0, 0.01] } ]
  })"));
  ASSERT_TRUE(parse.ok()) << toString(parse.errors.front());
  EXPECT_EQ(parse.config.name, "job");
  ASSERT_FALSE(parse.config.isPackingJob());
  const ExplicitJobConfig& c = parse.config.explicitBodies();
  const SimulationSettings& sim = c.simulation;
  EXPECT_EQ(c.seed, 1u);
  EXPECT_EQ(sim.material.density, 2500.0);
  EXPECT_EQ(sim.material.youngs_modulus, 1e7);
  EXPECT_EQ(sim.material.poisson_ratio, 0.29);
  EXPECT_EQ(sim.material.sliding_friction, 0.3);
  EXPECT_EQ(sim.material.rolling_friction, 0.002);
  EXPECT_EQ(sim.material.damping_normal, 0.3);
  EXPECT_EQ(sim.material.damping_tangential, 0.3);
  EXPECT_FALSE(sim.material.restitution.has_value());
  EXPECT_EQ(sim.wall_material.youngs_modulus, 1e7);
  EXPECT_EQ(c.mass_model, MassModel::Union);
  EXPECT_EQ(sim.gravity, Vec3(0, 0, -9.81));
  EXPECT_EQ(sim.time_step, 0.0);  // "auto"
  EXPECT_EQ(c.duration, 0.5);
  EXPECT_EQ(sim.threads, 0);
  EXPECT_EQ(c.record.every_steps, 100);
  EXPECT_EQ(c.initial_overlap_tolerance, 0.01);
  EXPECT_TRUE(c.walls.empty());
  ASSERT_EQ(c.bodies.size(), 1u);
  const BodyConfig& b = c.bodies[0];
  EXPECT_EQ(b.shape.type, ShapeSpec::Type::Sphere);
  EXPECT_EQ(b.shape.radius, 0.005);
  EXPECT_EQ(b.position, Vec3(0, 0, 0.01));
  EXPECT_EQ(b.orientation.coeffs(), Quat::Identity().coeffs());
  EXPECT_EQ(b.velocity, Vec3::Zero());
  EXPECT_EQ(b.angular_velocity, Vec3::Zero());
}

TEST(JobConfig, ShapesAreMappedWithTheirDefaults) {
  const auto parse = parseJobConfig(baseJob());
  ASSERT_TRUE(parse.ok()) << toString(parse.errors.front());
  const auto& bodies = parse.config.explicitBodies().bodies;
  ASSERT_EQ(bodies.size(), 4u);
  const ShapeSpec& cube = bodies[1].shape;
  EXPECT_EQ(cube.type, ShapeSpec::Type::Cube);
  EXPECT_EQ(cube.sides, Vec3::Constant(0.01));
  EXPECT_EQ(cube.spheres_per_edge, 4);
  EXPECT_DOUBLE_EQ(cube.sphere_radius, 0.01 / 6);
  const ShapeSpec& cuboid = bodies[2].shape;
  EXPECT_EQ(cuboid.type, ShapeSpec::Type::Cuboid);
  EXPECT_EQ(cuboid.sides, Vec3(0.01, 0.02, 0.03));
  EXPECT_DOUBLE_EQ(cuboid.sphere_radius, 0.01 / 4);  // longest / (n + 2) = 0.005, capped at shortest / 4
  const ShapeSpec& spheres = bodies[3].shape;
  EXPECT_EQ(spheres.type, ShapeSpec::Type::Spheres);
  ASSERT_EQ(spheres.centres.size(), 2u);
  EXPECT_EQ(spheres.centres[1], Vec3(0.005, 0, 0));
  EXPECT_EQ(spheres.radii, (std::vector<double>{0.004, 0.004}));
  ASSERT_EQ(parse.config.explicitBodies().walls.size(), 1u);
  EXPECT_EQ(parse.config.explicitBodies().walls[0].normal, Vec3::UnitZ());
  EXPECT_EQ(parse.config.explicitBodies().walls[0].motion.amplitude, 0.0);
}

TEST(JobConfig, GivenValuesAreKept) {
  json j = baseJob();
  j["name"] = "drop";
  j["seed"] = 7;
  j["mass_model"] = "solid";
  j["bodies"].erase(3);  // no solid form for a list of spheres
  j["time_step"] = 2e-6;
  j["threads"] = 2;
  j["gravity"] = {0, -9.81, 0};
  j["record"] = {{"every_steps", 1e3}};  // a whole number written as a float is an integer
  j["material"] = {{"restitution", 0.5}, {"sliding_friction", 0.4}};
  j["bodies"][1]["shape"]["spheres_per_edge"] = 3;
  j["bodies"][1]["shape"]["sphere_radius"] = 0.002;
  j["bodies"][1]["orientation"] = {2, 0, 0, 2};
  j["bodies"][1]["velocity"] = {1, 2, 3};
  j["bodies"][1]["angular_velocity"] = {4, 5, 6};
  j["walls"][0]["normal"] = {0, 3, 4};
  j["walls"][0]["motion"] = {{"axis", {0, 0, 2}}, {"amplitude", 1e-3}, {"frequency", 50}, {"phase", 0.5}};
  const auto parse = parseJobConfig(j);
  ASSERT_TRUE(parse.ok()) << toString(parse.errors.front());
  EXPECT_EQ(parse.config.name, "drop");
  const ExplicitJobConfig& c = parse.config.explicitBodies();
  const SimulationSettings& sim = c.simulation;
  EXPECT_EQ(c.seed, 7u);
  EXPECT_EQ(c.mass_model, MassModel::Solid);
  EXPECT_EQ(sim.time_step, 2e-6);
  EXPECT_EQ(sim.threads, 2);
  EXPECT_EQ(sim.gravity, Vec3(0, -9.81, 0));
  EXPECT_EQ(c.record.every_steps, 1000);
  EXPECT_EQ(sim.material.restitution, 0.5);
  EXPECT_EQ(sim.material.sliding_friction, 0.4);
  const BodyConfig& b = c.bodies[1];
  EXPECT_EQ(b.shape.spheres_per_edge, 3);
  EXPECT_EQ(b.shape.sphere_radius, 0.002);
  EXPECT_NEAR(b.orientation.w(), std::sqrt(0.5), 1e-15);  // normalised
  EXPECT_NEAR(b.orientation.z(), std::sqrt(0.5), 1e-15);
  EXPECT_EQ(b.velocity, Vec3(1, 2, 3));
  EXPECT_EQ(b.angular_velocity, Vec3(4, 5, 6));
  EXPECT_NEAR((c.walls[0].normal - Vec3(0, 0.6, 0.8)).norm(), 0, 1e-15);
  EXPECT_EQ(c.walls[0].motion.axis, Vec3::UnitZ());
  EXPECT_EQ(c.walls[0].motion.amplitude, 1e-3);
  EXPECT_EQ(c.walls[0].motion.frequency, 50);
  EXPECT_EQ(c.walls[0].motion.phase, 0.5);
}

TEST(JobConfig, WrittenJobReadsBackTheSame) {
  json j = baseJob();
  j["name"] = "round trip";
  j["material"] = {{"restitution", 0.7}, {"damping_tangential", 0.1}, {"damping_scope", "pair"}};
  j["wall_material"] = {{"youngs_modulus", 5e8}, {"damping_normal", 0.2}};
  j["bodies"][1]["orientation"] = {0.3, 0.1, -0.7, 0.2};  // not unit: normalised on input
  j["bodies"][2]["angular_velocity"] = {1.0 / 3, 0, 1e-300};
  j["walls"][0]["normal"] = {1, 1, 1};
  j["walls"][0]["motion"] = {{"axis", {1, 0, 1}}, {"amplitude", 1e-3}, {"frequency", 30}};
  for (const json& time_step : {json("auto"), json(1.0 / 3e5)}) {
    j["time_step"] = time_step;
    const auto first = parseJobConfig(j);
    ASSERT_TRUE(first.ok()) << toString(first.errors.front());
    const json written = toJson(first.config);
    EXPECT_EQ(written["version"], std::string(cubepackVersion()));
    EXPECT_EQ(written["time_step"], time_step);
    const auto second = parseJobConfig(written);
    ASSERT_TRUE(second.ok()) << toString(second.errors.front());
    EXPECT_EQ(second.config, first.config);
    EXPECT_EQ(toJson(second.config), written);
    // Through text too, as job.json is written and read.
    const auto third = parseJobConfigText(toJsonText(first.config));
    ASSERT_TRUE(third.ok()) << toString(third.errors.front());
    EXPECT_EQ(third.config, first.config);
  }
}

TEST(JobConfig, EqualityNoticesAChange) {
  const auto parse = parseJobConfig(baseJob());
  ASSERT_TRUE(parse.ok());
  JobConfig other = parse.config;
  EXPECT_EQ(other, parse.config);
  other.explicitBodies().bodies[3].shape.radii[1] = 0.003;
  EXPECT_FALSE(other == parse.config);
}

// ---- bad inputs: each names the field and the reason ----

struct BadInput {
  std::string name;
  std::function<void(json&)> edit;
  ConfigError expected;
};

void PrintTo(const BadInput& b, std::ostream* os) { *os << b.name; }

class JobConfigBadInput : public testing::TestWithParam<BadInput> {};

TEST_P(JobConfigBadInput, IsReportedWithFieldAndReason) {
  json j = baseJob();
  GetParam().edit(j);
  const auto parse = parseJobConfig(j);
  ASSERT_EQ(parse.errors.size(), 1u) << (parse.errors.empty() ? "no error" : toString(parse.errors.back()));
  EXPECT_EQ(parse.errors[0].field, GetParam().expected.field);
  EXPECT_EQ(parse.errors[0].message, GetParam().expected.message);
}

const double kInf = std::numeric_limits<double>::infinity();

INSTANTIATE_TEST_SUITE_P(
    Fields, JobConfigBadInput,
    testing::Values(
        BadInput{"UnknownBodyField", [](json& j) { j["bodies"][0]["colour"] = "red"; }, {"bodies[0].colour", "unknown field"}},
        BadInput{"UnknownTopLevelField", [](json& j) { j["particles"] = json::object(); }, {"particles", "unknown field"}},
        BadInput{"PackingSectionInExplicitJob", [](json& j) { j["particle"] = json::object(); },
                 {"particle", R"(for vibrated-packing jobs; this job lists "bodies")"}},
        BadInput{"ShortVector", [](json& j) { j["bodies"][3]["velocity"] = {1, 2}; },
                 {"bodies[3].velocity", "expected 3 finite numbers"}},
        BadInput{"VectorOfStrings", [](json& j) { j["bodies"][2]["angular_velocity"] = {"1", "2", "3"}; },
                 {"bodies[2].angular_velocity", "expected 3 finite numbers"}},
        BadInput{"InfiniteNumber", [](json& j) { j["bodies"][0]["position"] = {0, kInf, 0}; },
                 {"bodies[0].position", "expected 3 finite numbers"}},
        BadInput{"NanDuration", [](json& j) { j["duration"] = std::nan(""); }, {"duration", "expected a finite number"}},
        BadInput{"ZeroRadius", [](json& j) { j["bodies"][0]["shape"]["radius"] = 0; },
                 {"bodies[0].shape.radius", "must be > 0"}},
        BadInput{"NegativeSide", [](json& j) { j["bodies"][1]["shape"]["side"] = -0.01; },
                 {"bodies[1].shape.side", "must be > 0"}},
        BadInput{"PoissonRatioAtHalf", [](json& j) { j["material"]["poisson_ratio"] = 0.5; },
                 {"material.poisson_ratio", "must lie in (-1, 0.5)"}},
        BadInput{"PoissonRatioAtMinusOne", [](json& j) { j["wall_material"]["poisson_ratio"] = -1; },
                 {"wall_material.poisson_ratio", "must lie in (-1, 0.5)"}},
        BadInput{"NegativeFriction", [](json& j) { j["wall_material"]["sliding_friction"] = -0.1; },
                 {"wall_material.sliding_friction", "must be >= 0"}},
        BadInput{"NegativeRollingFriction", [](json& j) { j["material"]["rolling_friction"] = -1e-3; },
                 {"material.rolling_friction", "must be >= 0"}},
        BadInput{"ZeroDensity", [](json& j) { j["material"]["density"] = 0; }, {"material.density", "must be > 0"}},
        BadInput{"NegativeYoungsModulus", [](json& j) { j["material"]["youngs_modulus"] = -5; },
                 {"material.youngs_modulus", "must be > 0"}},
        BadInput{"ZeroTimeStep", [](json& j) { j["time_step"] = 0; }, {"time_step", R"(must be > 0 or "auto")"}},
        BadInput{"WordTimeStep", [](json& j) { j["time_step"] = "fast"; },
                 {"time_step", R"(expected "auto" or a number of seconds)"}},
        BadInput{"ZeroRestitution", [](json& j) { j["material"]["restitution"] = 0; },
                 {"material.restitution", "must lie in (0, 1]"}},
        BadInput{"RestitutionAboveOne", [](json& j) { j["material"]["restitution"] = 1.2; },
                 {"material.restitution", "must lie in (0, 1]"}},
        BadInput{"RestitutionAndDamping",
                 [](json& j) { j["material"] = {{"restitution", 0.5}, {"damping_normal", 0.2}}; },
                 {"material.restitution", "cannot be given together with damping_normal"}},
        BadInput{"UnknownDampingScope", [](json& j) { j["wall_material"]["damping_scope"] = "body"; },
                 {"wall_material.damping_scope", R"(expected "element" or "pair")"}},
        BadInput{"NegativeDamping", [](json& j) { j["wall_material"]["damping_tangential"] = -0.1; },
                 {"wall_material.damping_tangential", "must be >= 0"}},
        BadInput{"ZeroDuration", [](json& j) { j["duration"] = 0; }, {"duration", "must be > 0"}},
        BadInput{"MissingDuration", [](json& j) { j.erase("duration"); }, {"duration", "required when bodies are given"}},
        BadInput{"ZeroEverySteps", [](json& j) { j["record"] = {{"every_steps", 0}}; },
                 {"record.every_steps", "must be >= 1"}},
        BadInput{"FractionalEverySteps", [](json& j) { j["record"] = {{"every_steps", 2.5}}; },
                 {"record.every_steps", "expected an integer"}},
        BadInput{"OneSpherePerEdge", [](json& j) { j["bodies"][1]["shape"]["spheres_per_edge"] = 1; },
                 {"bodies[1].shape.spheres_per_edge", "must lie in [2, 20]"}},
        BadInput{"TooManySpheresPerEdge", [](json& j) { j["bodies"][2]["shape"]["spheres_per_edge"] = 21; },
                 {"bodies[2].shape.spheres_per_edge", "must lie in [2, 20]"}},
        BadInput{"SphereRadiusAboveHalfSide", [](json& j) { j["bodies"][1]["shape"]["sphere_radius"] = 0.006; },
                 {"bodies[1].shape.sphere_radius", "must satisfy 0 < r <= side/2"}},
        BadInput{"SphereRadiusAboveHalfShortestSide",
                 [](json& j) { j["bodies"][2]["shape"]["sphere_radius"] = 0.0051; },
                 {"bodies[2].shape.sphere_radius", "must satisfy 0 < r <= (shortest side)/2"}},
        BadInput{"NoBodies", [](json& j) { j["bodies"] = json::array(); },
                 {"bodies", R"(at least one body is required (leave "bodies" out for a vibrated-packing job))"}},
        BadInput{"BodiesNotAList", [](json& j) { j["bodies"] = json::object(); }, {"bodies", "expected an array"}},
        BadInput{"ZeroQuaternion", [](json& j) { j["bodies"][1]["orientation"] = {0, 0, 0, 0}; },
                 {"bodies[1].orientation", "zero quaternion cannot be normalised"}},
        BadInput{"ThreeNumberQuaternion", [](json& j) { j["bodies"][1]["orientation"] = {1, 0, 0}; },
                 {"bodies[1].orientation", "expected 4 finite numbers [w, x, y, z]"}},
        BadInput{"ZeroWallNormal", [](json& j) { j["walls"][0]["normal"] = {0, 0, 0}; },
                 {"walls[0].normal", "zero vector cannot be normalised"}},
        BadInput{"CylinderWall", [](json& j) { j["walls"][0]["type"] = "cylinder"; }, {"walls[0].type", R"(expected "plane")"}},
        BadInput{"NegativeAmplitude", [](json& j) { j["walls"][0]["motion"] = {{"amplitude", -1e-3}}; },
                 {"walls[0].motion.amplitude", "must be >= 0"}},
        BadInput{"UnknownShapeType", [](json& j) { j["bodies"][0]["shape"] = {{"type", "tetrahedron"}}; },
                 {"bodies[0].shape.type", R"(expected one of "sphere", "cube", "cuboid", "spheres")"}},
        BadInput{"CubeWithSides", [](json& j) { j["bodies"][1]["shape"]["sides"] = {0.01, 0.01, 0.01}; },
                 {"bodies[1].shape.sides", "unknown field"}},
        BadInput{"CubeWithoutSide", [](json& j) { j["bodies"][1]["shape"].erase("side"); },
                 {"bodies[1].shape.side", "required"}},
        BadInput{"MissingShape", [](json& j) { j["bodies"][2].erase("shape"); }, {"bodies[2].shape", "required"}},
        BadInput{"MissingPosition", [](json& j) { j["bodies"][2].erase("position"); }, {"bodies[2].position", "required"}},
        BadInput{"ShortSphereEntry", [](json& j) { j["bodies"][3]["shape"]["spheres"][1] = {0, 0, 0}; },
                 {"bodies[3].shape.spheres[1]", "expected 4 finite numbers [x, y, z, r]"}},
        BadInput{"ZeroSphereEntryRadius", [](json& j) { j["bodies"][3]["shape"]["spheres"][0][3] = 0; },
                 {"bodies[3].shape.spheres[0]", "radius must be > 0"}},
        BadInput{"SolidMassOfSpheres", [](json& j) { j["mass_model"] = "solid"; },
                 {"bodies[3].shape.type", R"(a list of spheres has no solid form: use "mass_model": "union")"}},
        BadInput{"UnknownMassModel", [](json& j) { j["mass_model"] = "voxel"; },
                 {"mass_model", R"(expected "union" or "solid")"}},
        BadInput{"GravityAsWord", [](json& j) { j["gravity"] = "down"; }, {"gravity", "expected 3 finite numbers"}},
        BadInput{"NameAsNumber", [](json& j) { j["name"] = 5; }, {"name", "expected a string"}},
        BadInput{"NegativeThreads", [](json& j) { j["threads"] = -1; }, {"threads", "must be >= 0 (0: all cores)"}},
        BadInput{"MaterialAsNumber", [](json& j) { j["material"] = 3; }, {"material", "expected an object"}},
        BadInput{"NegativeOverlapTolerance", [](json& j) { j["initial_overlap_tolerance"] = -0.1; },
                 {"initial_overlap_tolerance", "must be >= 0"}}),
    [](const testing::TestParamInfo<BadInput>& info) { return info.param.name; });

TEST(JobConfig, SeveralErrorsAreAllReported) {
  json j = baseJob();
  j["bodies"][0]["velocity"] = {1, 2};
  j["material"]["density"] = -1;
  j["walls"][0]["colour"] = "grey";
  const auto parse = parseJobConfig(j);
  const std::vector<ConfigError> expected{{"bodies[0].velocity", "expected 3 finite numbers"},
                                          {"walls[0].colour", "unknown field"},
                                          {"material.density", "must be > 0"}};
  EXPECT_EQ(parse.errors, expected);
}

TEST(JobConfig, SyntaxErrorGivesLineAndColumn) {
  const auto parse = parseJobConfigText("{\n  \"duration\": 0.1,\n  \"name\": x\n}\n");
  ASSERT_EQ(parse.errors.size(), 1u);
  EXPECT_EQ(parse.errors[0].field, "");
  EXPECT_EQ(parse.errors[0].message.rfind("line 3, column 11: ", 0), 0u) << parse.errors[0].message;
  EXPECT_NE(parse.errors[0].message.find("invalid literal"), std::string::npos) << parse.errors[0].message;
}

TEST(JobConfig, NumberTooLargeForADoubleIsRejectedWithItsPlace) {
  const auto parse = parseJobConfigText("{\n  \"duration\": 1e999\n}");
  ASSERT_EQ(parse.errors.size(), 1u);
  EXPECT_EQ(parse.errors[0].field, "");
  EXPECT_EQ(parse.errors[0].message, "line 2, column 15: number 1e999 is not a finite double");
}

TEST(JobConfig, NotAnObject) {
  const auto parse = parseJobConfigText("[1, 2]");
  ASSERT_EQ(parse.errors.size(), 1u);
  EXPECT_EQ(parse.errors[0], (ConfigError{"", "expected a JSON object"}));
}

TEST(JobConfig, MissingFileIsAnError) {
  const auto parse = loadJobConfig("/nonexistent/job.json");
  ASSERT_EQ(parse.errors.size(), 1u);
  EXPECT_EQ(parse.errors[0].field, "");
  EXPECT_NE(parse.errors[0].message.find("/nonexistent/job.json"), std::string::npos);
}

TEST(JobConfig, ExampleJobsAreValid) {
  for (const char* name : {"default.json", "impact.json", "cube_drop.json"}) {
    const auto parse = loadJobConfig(std::filesystem::path(CUBEPACK_SOURCE_DIR) / "examples" / name);
    EXPECT_TRUE(parse.ok()) << name << ": " << toString(parse.errors.front());
  }
}

TEST(JobConfig, BuiltInDefaultJobIsExamplesDefaultJson) {
  const auto parse = loadJobConfig(std::filesystem::path(CUBEPACK_SOURCE_DIR) / "examples" / "default.json");
  ASSERT_TRUE(parse.ok());
  EXPECT_EQ(toJson(defaultJob()), toJson(parse.config));
  EXPECT_EQ(defaultJob().name, "default");
  EXPECT_TRUE(defaultJob().isPackingJob());
}

}  // namespace
}  // namespace cubepack
