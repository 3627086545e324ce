// The renderer in a job and on the command line, run as a user runs them (no X server, DISPLAY unset): a tiny
// vibrated-packing job writes its snapshots, packing.pvd, packing.vtu and the pictures; `cubepack render` draws
// a result file, and names the option or file it cannot use.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "cubepack/render/png_bytes.hpp"

#include "cli_support.hpp"
#include "support/temp_folder.hpp"

namespace {

using namespace cli_support;
namespace fs = std::filesystem;
using nlohmann::json;

std::vector<std::uint8_t> readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

/// 100 cubes poured into a periodic cell of 4 x 4 cubes, vibrated 5 cycles, relaxed: the whole protocol in
/// seconds, with a snapshot every 2 cycles and small pictures, each snapshot with its own.
json tinyJob() {
  return json::parse(R"({ "name": "tiny", "seed": 1, "threads": 1,
    "particle": { "shape": "cube", "side": 0.01, "spheres_per_edge": 2, "count": 100 },
    "container": { "type": "box", "width": 0.04, "depth": 0.04, "periodic_xy": true },
    "vibration": { "axis": "z", "frequency": 50, "gamma": 2, "cycles": 5 },
    "relax": { "settle_energy": 1e-6, "min_time": 0.02, "max_time": 2 },
    "output": { "snapshots_every_cycles": 2,
                "png": { "color_by": "cn", "width": 400, "height": 300, "snapshots": true } } })");
}

class RenderCli : public test_support::TempFolderTest {
 protected:
  Outcome cubepack(const std::string& args) { return runIn(dir_, CUBEPACK_BINARY, args, "env -u DISPLAY"); }
};

// One job serves both checks: it takes seconds.
// A minute under the sanitizers; the picture and VTU code it drives is tested there on its own: Release only.
TEST_F(RenderCli, JobWritesSnapshotsAndPicturesAndRenderDrawsItsResultSlow) {
  std::ofstream(dir_ / "tiny.json") << tinyJob().dump(2);
  const Outcome job_run = cubepack("run tiny.json --out run");
  ASSERT_EQ(job_run.code, 0) << job_run.err;
  const fs::path run = dir_ / "run";
  // The job.json shows the filled-in picture settings.
  const json job = json::parse(readText(run / "job.json"));
  EXPECT_EQ(job["output"]["snapshots_every_cycles"], 2);
  EXPECT_EQ(job["output"]["png"], json::parse(R"({"color_by": "cn", "cut": false, "hide_walls": false,
                                                   "width": 400, "height": 300, "snapshots": true})"));

  // Snapshots at the end of the pour, after 2 and 4 of the 5 cycles, and at the end.
  const std::string pvd = readText(run / "packing.pvd");
  const std::regex entry(R"re(timestep="([^"]+)"[^>]*file="(packing_\d{4}\.vtu)")re");
  std::vector<double> times;
  std::vector<std::string> files;
  for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), entry); it != std::sregex_iterator(); ++it) {
    times.push_back(std::stod((*it)[1]));
    files.push_back((*it)[2]);
  }
  ASSERT_EQ(files.size(), 4u) << pvd;
  const json summary = json::parse(readText(run / "summary.json"));
  for (std::size_t i = 0; i < files.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "packing_%04zu.vtu", i);
    EXPECT_EQ(files[i], name);
    EXPECT_TRUE(fs::is_regular_file(run / files[i])) << files[i];
    if (i > 0) {
      EXPECT_GT(times[i], times[i - 1]);
    }
    fs::path png = run / files[i];
    png.replace_extension(".png");
    EXPECT_EQ(cubepack::render::decodePng(readBytes(png)).width, 400) << png;
  }
  // 2 cycles of 50 Hz apart during the vibration.
  EXPECT_NEAR(times[2] - times[1], 0.04, 0.004);
  EXPECT_EQ(readBytes(run / "packing.vtu"), readBytes(run / files.back()));

  for (const char* name : {"packing.png", "packing_orientation.png", "packing_cn.png", "density.png"}) {
    const cubepack::render::RgbImage image = cubepack::render::decodePng(readBytes(run / name));
    EXPECT_EQ(image.width, 400) << name;
    EXPECT_EQ(image.height, 300) << name;
  }
  // packing.png is coloured as the job asks: by CN.
  EXPECT_EQ(readBytes(run / "packing.png"), readBytes(run / "packing_cn.png"));
  EXPECT_NE(readBytes(run / "packing.png"), readBytes(run / "packing_orientation.png"));

  // `cubepack render` of its result.
  const Outcome o = cubepack("render run/result.h5 --color-by cn --cut --hide-walls --width 320 --height 200 --out cut.png");
  ASSERT_EQ(o.code, 0) << o.err;
  const cubepack::render::RgbImage image = cubepack::render::decodePng(readBytes(dir_ / "cut.png"));
  EXPECT_EQ(image.width, 320);
  EXPECT_EQ(image.height, 200);
  // Default: orientation, 1280 x 960, packing.png beside the result.
  fs::copy_file(dir_ / "run" / "result.h5", dir_ / "copy.h5", fs::copy_options::overwrite_existing);
  fs::create_directories(dir_ / "elsewhere");
  fs::rename(dir_ / "copy.h5", dir_ / "elsewhere" / "result.h5");
  const Outcome d = cubepack("render elsewhere/result.h5");
  ASSERT_EQ(d.code, 0) << d.err;
  EXPECT_EQ(cubepack::render::decodePng(readBytes(dir_ / "elsewhere" / "packing.png")).width, 1280);
}

TEST_F(RenderCli, RenderCommandNamesWhatItCannotUse) {
  const Outcome colour = cubepack("render result.h5 --color-by speed --out x.png");
  EXPECT_EQ(colour.code, 2);
  EXPECT_NE(colour.err.find("--color-by"), std::string::npos) << colour.err;
  const Outcome size = cubepack("render result.h5 --width 4 --out x.png");
  EXPECT_EQ(size.code, 2);
  EXPECT_NE(size.err.find("--width"), std::string::npos) << size.err;
  const Outcome missing = cubepack("render nowhere.h5");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("nowhere.h5"), std::string::npos) << missing.err;
  std::ofstream(dir_ / "junk.h5") << "not hdf5";
  const Outcome junk = cubepack("render junk.h5 --out x.png");
  EXPECT_EQ(junk.code, 2);
  EXPECT_NE(junk.err.find("junk.h5"), std::string::npos) << junk.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
}

}  // namespace
