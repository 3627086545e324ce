// Studies: the study document's checks (every bad field named), its expansion into members, the grouping over
// seeds against a table worked by hand, the pour shared by members that differ only in their vibration, and a
// study killed with SIGKILL and run again.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <thread>

#include "cli_support.hpp"
#include "cubepack/jobs/study_config.hpp"
#include "cubepack/jobs/study_results.hpp"
#include "cubepack/jobs/study_runner.hpp"
#include "cubepack/vibrated_packing.hpp"

namespace cubepack {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;
using cli_support::withoutWallTime;

/// A bed small enough to pour and shake in a second or two.
ordered_json tinyBase() {
  return ordered_json::parse(R"({
    "threads": 1,
    "particle": { "count": 100, "spheres_per_edge": 2 },
    "container": { "width": 0.05, "depth": 0.05 },
    "material": { "sliding_friction": 1.0 },
    "pour": { "max_time": 1.0, "min_time": 0.05 },
    "vibration": { "frequency": 50, "cycles": 4 },
    "relax": { "min_time": 0.05, "max_time": 0.4 },
    "output": { "snapshots_every_cycles": 0, "png": { "width": 160, "height": 120 } }
  })");
}

ordered_json tinyStudy() {
  ordered_json s;
  s["name"] = "tiny";
  s["base"] = tinyBase();
  s["vary"] = {{"vibration.gamma", {1, 3}}};
  s["seeds"] = 2;
  return s;
}

// ---- the document ----

struct BadStudy {
  std::string name;
  std::function<void(ordered_json&)> edit;
  ConfigError expected;
};

void PrintTo(const BadStudy& b, std::ostream* os) { *os << b.name; }

class StudyBadInput : public testing::TestWithParam<BadStudy> {};

TEST_P(StudyBadInput, IsReportedWithFieldAndReason) {
  ordered_json s = tinyStudy();
  GetParam().edit(s);
  StudyLimits limits;
  limits.max_members = 8;
  limits.job.max_particles = 100;
  const StudyParse parse = parseStudy(s, limits);
  ASSERT_FALSE(parse.ok());
  EXPECT_TRUE(parse.members.empty());
  EXPECT_EQ(parse.errors.front(), GetParam().expected) << toString(parse.errors.front());
}

INSTANTIATE_TEST_SUITE_P(
    Fields, StudyBadInput,
    testing::Values(
        BadStudy{"unknown", [](ordered_json& s) { s["sweep"] = 1; }, {"sweep", "unknown field"}},
        BadStudy{"no_vary", [](ordered_json& s) { s.erase("vary"); },
                 {"vary", "required: the job fields the study varies and their values"}},
        BadStudy{"vary_not_object", [](ordered_json& s) { s["vary"] = ordered_json::array(); },
                 {"vary", R"(expected an object of one or more job fields and their values, e.g. {"vibration.gamma": [1, 2, 3]})"}},
        BadStudy{"values_not_list", [](ordered_json& s) { s["vary"]["vibration.gamma"] = 2; },
                 {"vary.vibration.gamma", "expected a non-empty list of values"}},
        BadStudy{"empty_values", [](ordered_json& s) { s["vary"]["vibration.gamma"] = ordered_json::array(); },
                 {"vary.vibration.gamma", "expected a non-empty list of values"}},
        BadStudy{"bad_path", [](ordered_json& s) { s["vary"] = {{"vibration..gamma", {1}}}; },
                 {"vary.vibration..gamma", "expected a job field path such as vibration.gamma"}},
        BadStudy{"vary_seed", [](ordered_json& s) { s["vary"] = {{"seed", {1, 2}}}; },
                 {"vary.seed", R"(give the seeds with "seeds")"}},
        BadStudy{"duplicate_value", [](ordered_json& s) { s["vary"]["vibration.gamma"] = {1, 2, 1}; },
                 {"vary.vibration.gamma[2]", "value 1 is given twice"}},
        BadStudy{"combine", [](ordered_json& s) { s["combine"] = "cross"; },
                 {"combine", R"(expected "product" (every combination) or "zip" (the i-th values together))"}},
        BadStudy{"zip_lengths",
                 [](ordered_json& s) {
                   s["combine"] = "zip";
                   s["vary"] = {{"vibration.amplitude", {1e-4, 2e-4}}, {"vibration.frequency", {50, 40, 30}}};
                 },
                 {"vary.vibration.frequency",
                  "has 3 values and vary.vibration.amplitude 2; zip takes their i-th values together, so they must have as many"}},
        BadStudy{"zip_point_twice",
                 [](ordered_json& s) {
                   // An axis may repeat a value under zip (amplitude 1e-4 twice) while the points differ; a point
                   // whose values all repeat an earlier one's may not.
                   s["combine"] = "zip";
                   s["vary"] = {{"vibration.amplitude", {1e-4, 1e-4, 2e-4, 1e-4}}, {"vibration.frequency", {50, 40, 30, 40}}};
                 },
                 {"vary.vibration.amplitude[3]", "point 3 has the values of an earlier point"}},
        BadStudy{"seeds_zero", [](ordered_json& s) { s["seeds"] = 0; }, {"seeds", "a count of seeds must lie in [1, 1000]"}},
        BadStudy{"seeds_twice", [](ordered_json& s) { s["seeds"] = {3, 3}; }, {"seeds[1]", "seed 3 is given twice"}},
        BadStudy{"seeds_negative", [](ordered_json& s) { s["seeds"] = {-1}; },
                 {"seeds[0]", "expected a seed: an integer in [0, 2147483647]"}},
        BadStudy{"base_bodies", [](ordered_json& s) { s["base"]["bodies"] = ordered_json::array(); },
                 {"base.bodies", "a study varies vibrated-packing jobs; explicit-body jobs run with cubepack run"}},
        BadStudy{"base_seed", [](ordered_json& s) { s["base"]["seed"] = 4; }, {"base.seed", R"(give the seeds with "seeds")"}},
        BadStudy{"bad_value", [](ordered_json& s) { s["vary"]["vibration.gamma"] = {1, -1}; },
                 {"vary.vibration.gamma[1]", "must be > 0 (vibration.gamma = -1)"}},
        BadStudy{"wrong_type_value", [](ordered_json& s) { s["vary"]["vibration.gamma"] = {1, "two"}; },
                 {"vary.vibration.gamma[1]", "expected a number (vibration.gamma = two)"}},
        BadStudy{"unknown_varied_field", [](ordered_json& s) { s["vary"] = {{"vibration.gama", {1, 2}}}; },
                 {"vary.vibration.gama[0]", "unknown field (vibration.gama = 1)"}},
        BadStudy{"base_field", [](ordered_json& s) { s["base"]["particle"]["count"] = 0; },
                 {"base.particle.count", "must lie in [1, 200000]"}},
        BadStudy{"too_many_members", [](ordered_json& s) { s["vary"]["vibration.gamma"] = {1, 2, 3, 4, 5}; },
                 {"vary", "10 members (5 points x 2 seeds) are more than the limit of 8 (--max-study-members)"}},
        BadStudy{"member_over_job_limit", [](ordered_json& s) { s["vary"] = {{"particle.count", {50, 150}}}; },
                 {"vary.particle.count[1]",
                  "150 particles are more than this server's limit of 100 (--max-particles) (particle.count = 150)"}}),
    [](const testing::TestParamInfo<BadStudy>& info) { return info.param.name; });

TEST(Study, ProductOfTwoAxesTimesSeedsInOrderWithNamesThatSayTheirValues) {
  ordered_json s = tinyStudy();
  s["vary"] = {{"vibration.gamma", {1, 2.5}}, {"container.width", {0.05, 0.06, 0.07}}};
  s["seeds"] = {7, 9};
  const StudyParse parse = parseStudy(s);
  ASSERT_TRUE(parse.ok()) << toString(parse.errors.front());
  ASSERT_EQ(parse.members.size(), 12u);  // 2 x 3 points x 2 seeds
  const StudyMember& m = parse.members[3];  // gamma 1, width 0.06, seed 9: the last axis and the seed fastest
  EXPECT_EQ(m.point, 1);
  EXPECT_EQ(m.seed, 9);
  EXPECT_EQ(m.name, "gamma=1_width=0.06_seed=9");
  EXPECT_EQ(m.job.name, "tiny/gamma=1_width=0.06_seed=9");
  const PackingJob& job = m.job.packing().job;
  EXPECT_EQ(job.seed, 9u);
  EXPECT_EQ(job.vibration.gamma, 1.0);
  EXPECT_EQ(job.container.width, 0.06);
  EXPECT_EQ(job.count, 100);  // from the base
  EXPECT_EQ(parse.members[11].name, "gamma=2.5_width=0.07_seed=9");
  EXPECT_EQ(parse.members[11].point, 5);
  // study.json holds the study with its defaults filled in, and reads back the same.
  const ordered_json written = toJson(parse.config);
  EXPECT_EQ(written["combine"], "product");
  EXPECT_EQ(written["seeds"], ordered_json({7, 9}));
  const StudyParse again = parseStudy(written);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(toJson(again.config), written);
  EXPECT_EQ(again.members.size(), 12u);
}

TEST(Study, ZipPairsTheValuesOfItsAxes) {
  ordered_json s = tinyStudy();
  s["combine"] = "zip";
  // A and f together at fixed gamma = A (2 pi f)^2 / g.
  s["vary"] = {{"vibration.amplitude", {1.98786e-4, 4.47268e-4}}, {"vibration.frequency", {50, 33.3333}}};
  s["seeds"] = 1;
  const StudyParse parse = parseStudy(s);
  ASSERT_TRUE(parse.ok()) << toString(parse.errors.front());
  ASSERT_EQ(parse.members.size(), 2u);
  EXPECT_EQ(parse.members[1].name, "amplitude=0.000447268_frequency=33.3333_seed=1");
  for (const StudyMember& m : parse.members) EXPECT_NEAR(m.job.packing().job.vibration.gamma, 2.0, 1e-4);
}

TEST(Study, ManyAxesNameTheMembersByTheirPointSoTheFoldersStayShort) {
  ordered_json s = tinyStudy();
  s["combine"] = "zip";
  s["vary"] = {{"material.sliding_friction", {0.3, 0.6}},   {"wall_material.sliding_friction", {0.3, 0.6}},
               {"material.rolling_friction", {0.002, 0.02}}, {"wall_material.rolling_friction", {0.002, 0.02}},
               {"material.damping_normal", {0.3, 0.1}},     {"wall_material.damping_normal", {0.3, 0.1}},
               {"material.youngs_modulus", {1e7, 1e8}},     {"wall_material.youngs_modulus", {1e7, 1e8}}};
  s["seeds"] = 2;
  const StudyParse parse = parseStudy(s);
  ASSERT_TRUE(parse.ok()) << toString(parse.errors.front());
  ASSERT_EQ(parse.members.size(), 4u);
  EXPECT_EQ(parse.members[0].name, "point=0_seed=1");
  EXPECT_EQ(parse.members[3].name, "point=1_seed=2");
  EXPECT_EQ(parse.members[3].job.name, "tiny/point=1_seed=2");
}

// ---- grouping over seeds ----

MemberRow row(const StudyMember& m, const std::string& pour, double loose, double final_density, double p4, int cubes,
              double loose_p4 = 0) {
  PackingResult r;
  r.loose.density.solid = loose;
  r.loose.orientation.p4 = loose_p4;
  r.final_packing.density.solid = final_density;
  r.final_packing.orientation.p4 = p4;
  r.final_packing.orientation.bodies.assign(static_cast<std::size_t>(cubes), 0);
  return memberRow(m, pour, r);
}

TEST(Study, GroupsOverSeedsAsATableWorkedByHand) {
  ordered_json s = tinyStudy();
  s["vary"] = {{"vibration.gamma", {1, 2, 3}}};
  s["seeds"] = 3;
  const StudyParse study = parseStudy(s);
  ASSERT_TRUE(study.ok());
  const auto& m = study.members;
  // Three pours (one per seed), loose 0.58, 0.60, 0.62, each with the P4 of a poured bed, 0.12; final densities
  // per point and seed below. With 400 cubes in the region the random P4 baseline is the pour's P4 plus
  // 3.5 sqrt(4 / (21 400)) = 0.07638: 0.19638.
  const double finals[3][3] = {{0.60, 0.62, 0.64}, {0.64, 0.66, 0.65}, {0.70, 0.70, 0.70}};
  const double p4s[3] = {0.15, 0.19, 0.30};  // the last point has ordered; the first two are above 0.0764, not 0.196
  const double looses[3] = {0.58, 0.60, 0.62};
  std::vector<MemberRow> rows;
  for (const StudyMember& member : m)
    rows.push_back(row(member, "seed=" + std::to_string(member.seed), looses[member.seed - 1],
                       finals[member.point][member.seed - 1], p4s[member.point], 400, 0.12));
  rows.back() = pendingRow(m.back(), "seed=3", MemberStatus::Failed, "boom");  // point 2, seed 3: no result
  const StudySummary summary = summarizeStudy(study, rows);
  ASSERT_EQ(summary.points.size(), 3u);
  const auto& names = memberQuantityNames();
  const int fin = static_cast<int>(std::find(names.begin(), names.end(), "final_density") - names.begin());
  EXPECT_NEAR(summary.points[0].mean[fin], 0.62, 1e-12);
  EXPECT_NEAR(summary.points[0].sd[fin], 0.02, 1e-12);      // sqrt(((-0.02)^2 + 0 + 0.02^2) / 2)
  EXPECT_NEAR(summary.points[1].mean[fin], 0.65, 1e-12);
  EXPECT_NEAR(summary.points[1].sd[fin], 0.01, 1e-12);      // sqrt((0.01^2 + 0.01^2 + 0) / 2)
  EXPECT_EQ(summary.points[2].members, 2);                  // the failed member is not counted
  EXPECT_EQ(summary.points[2].count[fin], 2);
  EXPECT_NEAR(summary.points[2].sd[fin], 0.0, 1e-12);
  ASSERT_TRUE(summary.rlp);
  EXPECT_EQ(summary.rlp->count, 3);                         // one per pour, not one per member
  EXPECT_NEAR(summary.rlp->value, 0.60, 1e-12);
  EXPECT_NEAR(summary.rlp->sd, 0.02, 1e-12);
  ASSERT_TRUE(summary.rcp);
  EXPECT_EQ(summary.rcp->point, 1);                         // 0.70 is denser, but ordered (P4 0.30 > 0.196)
  EXPECT_NEAR(summary.rcp->value, 0.65, 1e-12);
  EXPECT_NEAR(summary.rcp->sd, 0.01, 1e-12);
  EXPECT_NEAR(p4RandomLimit(400), 0.0763763, 1e-6);
  const int p4_random = memberQuantity("p4_random");
  EXPECT_NEAR(summary.points[0].mean[p4_random], 0.12 + 0.0763763, 1e-6);
  EXPECT_NEAR(summary.points[0].mean[memberQuantity("loose_p4")], 0.12, 1e-12);
  const ordered_json j = summaryJson(study.config, summary);
  EXPECT_EQ(j["rcp"]["values"]["vibration.gamma"], 2);
  EXPECT_EQ(j["points"][0]["quantities"]["final_density"]["n"], 3);
}

// ---- one pour per seed ----

TEST(Study, SameSeedTwoGammasPourTheSameLoosePackingBitForBitSlow) {
  auto loose = [](double gamma) {
    ordered_json s = tinyStudy();
    s["vary"] = {{"vibration.gamma", {gamma}}};
    s["seeds"] = {5};
    const StudyParse study = parseStudy(s);
    EXPECT_TRUE(study.ok());
    VibratedPacking packing(study.members.at(0).job.packing().job);
    while (packing.phase() == Phase::Pour) packing.advance();
    return std::make_pair(packing.job().simulation.time_step, packing.snapshot());
  };
  const auto [dt1, a] = loose(1.5);
  const auto [dt2, b] = loose(4.0);
  EXPECT_EQ(dt1, dt2);
  EXPECT_EQ(a.time, b.time);
  ASSERT_EQ(a.position.size(), b.position.size());
  for (std::size_t i = 0; i < a.position.size(); ++i) {
    EXPECT_EQ(a.position[i], b.position[i]) << i;
    EXPECT_EQ(a.orientation[i].coeffs(), b.orientation[i].coeffs()) << i;
  }
}

TEST(Study, MembersTableShowsAMemberRunningWhileItRuns) {
  ordered_json s = tinyStudy();
  s["vary"] = {{"vibration.gamma", {2}}};
  s["seeds"] = {1};
  const StudyParse study = parseStudy(s);
  ASSERT_TRUE(study.ok());
  const fs::path out = fs::temp_directory_path() / ("cubepack-study-running-" + std::to_string(::getpid()));
  fs::remove_all(out);
  StudyRunOptions options;
  options.out = out;
  options.parallel = 1;
  std::string status_in_table;
  bool stop = false;
  options.on_member = [&](const MemberRow& row) {
    if (row.status != MemberStatus::Running) return;
    const auto lines = cli_support::lines(cli_support::readText(out / "members.csv"));
    ASSERT_GE(lines.size(), 2u);
    const auto header = cli_support::fields(lines[0]);
    const auto values = cli_support::fields(lines[1]);
    const auto column = std::find(header.begin(), header.end(), "status") - header.begin();
    ASSERT_LT(column, static_cast<long>(values.size()));
    status_in_table = values[column];
    stop = true;  // nothing more to see: the member checkpoints and the study returns
  };
  options.stop_requested = [&] { return stop; };
  const StudyRunOutcome outcome = runStudy(study, options);
  EXPECT_FALSE(outcome.finished);
  EXPECT_EQ(status_in_table, "running");
  fs::remove_all(out);
}

TEST(Study, ExampleStudiesReadAndExpand) {
  const fs::path folder = fs::path(CUBEPACK_SOURCE_DIR) / "examples" / "studies";
  int studies = 0;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() != ".json") continue;
    const StudyParse study = loadStudy(entry.path());
    ASSERT_TRUE(study.ok()) << entry.path() << ": " << toString(study.errors.front());
    EXPECT_GE(study.config.seeds.size(), 3u) << entry.path();
    EXPECT_GE(study.members.size(), 3u) << entry.path();
    ++studies;
  }
  EXPECT_EQ(studies, 25);
}

// ---- the command ----

class StudyCommand : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cubepack-study-" + std::to_string(::getpid()) + "-" +
                                        testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "tiny.json") << tinyStudy().dump(2);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// Slow: three whole tiny studies; over three minutes under the sanitizers, where the server's study tests run
// the same runner's members.
TEST_F(StudyCommand, KilledStudyRunAgainSkipsFinishedMembersAndEndsAsAnUninterruptedOneSlow) {
  const auto whole = cli_support::runIn(dir_, CUBEPACK_BINARY, "study tiny.json --out whole --parallel 2");
  ASSERT_EQ(whole.code, 0) << whole.err;
  EXPECT_NE(whole.out.find("RLP "), std::string::npos) << whole.out;
  for (const char* name : {"study.json", "members.csv", "summary.csv", "summary.json", "density_vs_gamma.png",
                           "cn_vs_density.png", "p4_vs_density.png", "face_face_vs_density.png"})
    EXPECT_TRUE(fs::exists(dir_ / "whole" / name)) << name;

  // The same study, killed once its first member has finished.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::chdir(dir_.c_str());
    ::execl(CUBEPACK_BINARY, CUBEPACK_BINARY, "study", "tiny.json", "--out", "killed", "--parallel", "1",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const fs::path first = dir_ / "killed" / "members" / "gamma=1_seed=1" / "result.h5";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(first) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(fs::exists(first));
  ASSERT_FALSE(fs::exists(dir_ / "killed" / "members" / "gamma=3_seed=2" / "result.h5")) << "the kill came too late";
  const auto written = fs::last_write_time(first);

  const auto again = cli_support::runIn(dir_, CUBEPACK_BINARY, "study --resume killed");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(fs::last_write_time(first), written);  // not run again
  using cli_support::readText;
  EXPECT_EQ(withoutWallTime(readText(dir_ / "killed" / "members.csv")), withoutWallTime(readText(dir_ / "whole" / "members.csv")));
  for (const char* member : {"gamma=1_seed=1", "gamma=1_seed=2", "gamma=3_seed=1", "gamma=3_seed=2"}) {
    EXPECT_EQ(readText(dir_ / "killed" / "members" / member / "series.csv"),
              readText(dir_ / "whole" / "members" / member / "series.csv"))
        << member;
  }
  // Another study in the same folder is refused, and nothing there is touched.
  auto other = tinyStudy();
  other["seeds"] = 3;
  std::ofstream(dir_ / "other.json") << other.dump();
  const auto refused = cli_support::runIn(dir_, CUBEPACK_BINARY, "study other.json --out killed");
  EXPECT_EQ(refused.code, 1);
  EXPECT_NE(refused.err.find("holds another study"), std::string::npos) << refused.err;
}

// A study stopped with SIGTERM (a scheduler's or a user's kill) stops its running member at its next step with a
// checkpoint and exits 1 saying how to go on, instead of dying with the work since the last periodic checkpoint.
TEST_F(StudyCommand, SigtermStopsTheRunningMemberWithACheckpointAndExits1) {
  auto s = tinyStudy();
  s["vary"]["vibration.gamma"] = {1};
  s["seeds"] = 1;
  s["base"]["vibration"]["cycles"] = 2000;  // far longer than the test waits: the member is running when stopped
  s["base"]["output"]["checkpoint_every"] = 3600;  // no periodic checkpoint: the one found is the stop's
  std::ofstream(dir_ / "long.json") << s.dump();
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::chdir(dir_.c_str());
    if (std::FILE* f = std::freopen("stderr.txt", "w", stderr); !f) ::_exit(126);
    ::execl(CUBEPACK_BINARY, CUBEPACK_BINARY, "study", "long.json", "--out", "stopped", "--parallel", "1",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const fs::path member = dir_ / "stopped" / "members" / "gamma=1_seed=1";
  auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(member / "series.csv") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(fs::exists(member / "series.csv")) << "the member did not start";
  ::kill(child, SIGTERM);
  int status = 0;
  deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (::waitpid(child, &status, WNOHANG) == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (!WIFEXITED(status) && !WIFSIGNALED(status)) {
    ::kill(child, SIGKILL);
    ::waitpid(child, &status, 0);
    FAIL() << "the study did not stop within a minute of SIGTERM";
  }
  ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const std::string err = cli_support::readText(dir_ / "stderr.txt");
  EXPECT_NE(err.find("stopped before its end"), std::string::npos) << err;
  EXPECT_NE(err.find("--resume"), std::string::npos) << err;
  EXPECT_TRUE(fs::exists(member / "checkpoint.h5"));
  EXPECT_FALSE(fs::exists(member / "result.h5"));
  EXPECT_EQ(cli_support::readText(dir_ / "stopped" / "members.csv").find(",done,"), std::string::npos);
}

TEST_F(StudyCommand, ValidatePrintsTheFilledStudyAndItsMembers) {
  const auto o = cli_support::runIn(dir_, CUBEPACK_BINARY, "validate tiny.json");
  ASSERT_EQ(o.code, 0) << o.err;
  const auto j = nlohmann::json::parse(o.out);
  EXPECT_EQ(j["combine"], "product");
  EXPECT_EQ(j["seeds"], nlohmann::json({1, 2}));
  ASSERT_EQ(j["members"].size(), 4u);
  EXPECT_EQ(j["members"][3], "gamma=3_seed=2");
}

TEST_F(StudyCommand, BadStudyExits2NamingTheField) {
  auto s = tinyStudy();
  s["vary"]["vibration.gamma"] = {1, 0};
  std::ofstream(dir_ / "bad.json") << s.dump();
  const auto o = cli_support::runIn(dir_, CUBEPACK_BINARY, "study bad.json --out bad");
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.err, "vary.vibration.gamma[1]: must be > 0 (vibration.gamma = 0)\n");
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

}  // namespace
}  // namespace cubepack
