// `cubepack study --executor slurm` against a real one-node Slurm cluster: the pours and the members go as job
// arrays, a last job writes the tables, and those equal the tables of the same study run here.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "support/slurm_cluster.hpp"
#include "support/temp_folder.hpp"

namespace {

using namespace cli_support;
using nlohmann::json;

/// A two-member study (Γ = 2 and 4, one seed) of a 40-cube job: one shared pour, two short members.
json twoMemberStudy() {
  return json::parse(R"({ "name": "two", "seeds": 1, "vary": { "vibration.gamma": [2, 4] },
    "base": { "threads": 1,
      "particle": { "shape": "cube", "side": 0.01, "spheres_per_edge": 2, "count": 40 },
      "container": { "type": "box", "width": 0.035, "depth": 0.035, "periodic_xy": true },
      "vibration": { "axis": "z", "frequency": 50, "cycles": 2 },
      "relax": { "settle_energy": 1e-6, "min_time": 0.02, "max_time": 2 },
      "output": { "probe_samples": 2000, "progress_every": 400 } } })");
}

// Two whole studies (one on the cluster, one here): Release only.
TEST(SlurmCli, StudyRunsAsArraysAndEndsWithTheTablesOfALocalStudySlow) {
  test_support::SlurmCluster cluster;
  if (!cluster.ready()) {
    if (cluster.why().find("is missing") != std::string::npos) GTEST_SKIP() << cluster.why();
    FAIL() << cluster.why();
  }
  test_support::TempFolder dir;
  const fs::path study = dir.path() / "two.json";
  { std::ofstream(study) << twoMemberStudy().dump(); }

  const Outcome submitted = runIn(dir.path(), CUBEPACK_BINARY,
                                  "study two.json --executor slurm --parallel 2 --out on-slurm");
  ASSERT_EQ(submitted.code, 0) << submitted.err;
  EXPECT_NE(submitted.out.find("pours array"), std::string::npos) << submitted.out;
  const std::string arrays = readText(dir.path() / "on-slurm" / "slurm" / "members.sh");
  EXPECT_NE(arrays.find("--pour-from="), std::string::npos);

  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(4);
  while (std::chrono::steady_clock::now() < deadline &&
         !test_support::SlurmCluster::run("squeue --me --noheader --format=%i").empty())
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const std::string slurm_table = readText(dir.path() / "on-slurm" / "members.csv");
  ASSERT_FALSE(slurm_table.empty()) << readText(dir.path() / "on-slurm" / "slurm" / "slurm-"
                                                                                  "collect.out");
  EXPECT_EQ(lines(slurm_table).size(), 3u) << slurm_table;
  EXPECT_TRUE(fs::exists(dir.path() / "on-slurm" / "summary.json"));

  const Outcome local = runIn(dir.path(), CUBEPACK_BINARY, "study two.json --parallel 2 --out here");
  ASSERT_EQ(local.code, 0) << local.err;
  EXPECT_EQ(withoutWallTime(slurm_table), withoutWallTime(readText(dir.path() / "here" / "members.csv")));
}

TEST(SlurmCli, StudyWithoutAReachableSlurmIsAClearError) {
  test_support::TempFolder dir;
  { std::ofstream(dir.path() / "two.json") << twoMemberStudy().dump(); }
  { std::ofstream(dir.path() / "slurm.conf") << "ClusterName=none\nSlurmctldHost=localhost\nSlurmctldPort=1\n"; }
  const Outcome o = runIn(dir.path(), CUBEPACK_BINARY, "study two.json --executor slurm --out x",
                          "SLURM_CONF=" + quoted(dir.path() / "slurm.conf"));
  EXPECT_EQ(o.code, 1) << o.out << o.err;
  EXPECT_NE(o.err.find("sbatch failed"), std::string::npos) << o.err;
}

}  // namespace
