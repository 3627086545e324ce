// packing.vtu and packing.pvd read back by an independent reader: VTK's Python XML readers (python3-vtk9), the
// same readers ParaView uses. A constructed packing fixes every value: an aligned crystal's CN, corners and
// colours.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "constructed_packings.hpp"
#include "cubepack/analysis/ipf_color.hpp"
#include "cubepack/render/pvd_file.hpp"
#include "cubepack/render/vtu_file.hpp"
#include "support/temp_folder.hpp"

using namespace cubepack;
using namespace cubepack::render;
namespace fs = std::filesystem;

namespace {

constexpr const char* kPython = "/usr/bin/python3";

bool pythonHasVtk() { return std::system("/usr/bin/python3 -c 'import vtk' >/dev/null 2>&1") == 0; }

/// Run a Python script and parse the JSON it prints.
nlohmann::json runPython(const fs::path& dir, const std::string& script) {
  const fs::path file = dir / "check.py";
  std::ofstream(file) << script;
  const fs::path out = dir / "check.json";
  const std::string command = std::string(kPython) + " " + file.string() + " > " + out.string();
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream in(out);
  std::stringstream text;
  text << in.rdbuf();
  return nlohmann::json::parse(text.str());
}

class RenderVtu : public test_support::TempFolderTest {
 protected:
  void SetUp() override {
    if (!pythonHasVtk()) GTEST_SKIP() << kPython << " has no vtk module (Debian package python3-vtk9)";
  }
};

// Reads a .vtu and prints what the checks need as JSON.
constexpr const char* kReadVtu = R"(
import json, math, sys, vtk
from vtk.util.numpy_support import vtk_to_numpy
r = vtk.vtkXMLUnstructuredGridReader()
r.SetFileName(sys.argv[1] if len(sys.argv) > 1 else "packing.vtu")
r.Update()
g = r.GetOutput()
cd, fd = g.GetCellData(), g.GetFieldData()
out = {
  "cells": g.GetNumberOfCells(),
  "types": sorted(set(g.GetCellType(i) for i in range(g.GetNumberOfCells()))),
  "points_per_cell": sorted(set(g.GetCell(i).GetNumberOfPoints() for i in range(g.GetNumberOfCells()))),
  "arrays": sorted(cd.GetArrayName(i) for i in range(cd.GetNumberOfArrays())),
  "body_id": vtk_to_numpy(cd.GetArray("body_id")).tolist(),
  "cn": vtk_to_numpy(cd.GetArray("coordination_number")).tolist(),
  "color": vtk_to_numpy(cd.GetArray("orientation_color")).tolist(),
  "angle": vtk_to_numpy(cd.GetArray("axis_angle_to_z")).tolist(),
  "speed": vtk_to_numpy(cd.GetArray("speed")).tolist(),
  "in_region": vtk_to_numpy(cd.GetArray("in_sampling_region")).tolist(),
  "time": fd.GetArray("time").GetValue(0),
  "density": (lambda d: None if math.isnan(d) else d)(fd.GetArray("density").GetValue(0)),
  "phase": fd.GetAbstractArray("phase").GetValue(0),
  "name": fd.GetAbstractArray("name").GetValue(0),
  "cell0": [list(g.GetCell(0).GetPoints().GetPoint(k)) for k in range(8)],
  "volume0": abs(vtk.vtkMeshQuality.HexVolume(g.GetCell(0))),
}
print(json.dumps(out))
)";

}  // namespace

TEST_F(RenderVtu, AlignedCrystalReadsBackWithItsArrays) {
  const Snapshot crystal = constructed::alignedCrystal(4, 4, 3);
  writePackingVtu(dir_ / "packing.vtu", crystal, PackingFrame{"crystal", 1.5, "done", 0.62});
  const nlohmann::json j = runPython(dir_, "import os; os.chdir('" + dir_.string() + "')\n" + kReadVtu);

  ASSERT_EQ(j["cells"], 48);
  EXPECT_EQ(j["types"], nlohmann::json::array({12}));  // VTK_HEXAHEDRON
  EXPECT_EQ(j["points_per_cell"], nlohmann::json::array({8}));
  EXPECT_EQ(j["arrays"], nlohmann::json::parse(R"(["axis_angle_to_z", "body_id", "coordination_number",
                                                   "in_sampling_region", "orientation_color", "speed"])"));
  EXPECT_DOUBLE_EQ(j["time"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(j["density"].get<double>(), 0.62);
  EXPECT_EQ(j["phase"], "done");
  EXPECT_EQ(j["name"], "crystal");

  // CN of a 4 x 4 x 3 crystal: 3 + (touching neighbours along x) ... counted per axis: a cube has a neighbour on
  // each side where it is not on the face of the block.
  for (int b = 0; b < 48; ++b) {
    const int i = b % 4, jy = (b / 4) % 4, k = b / 16;
    auto inner = [](int c, int n) { return (c > 0) + (c < n - 1); };
    EXPECT_EQ(j["body_id"][b], b);
    EXPECT_EQ(j["cn"][b], inner(i, 4) + inner(jy, 4) + inner(k, 3)) << "body " << b;
    // Aligned cubes: [001] red, no tilt.
    EXPECT_EQ(j["color"][b], nlohmann::json::array({255, 0, 0}));
    EXPECT_NEAR(j["angle"][b].get<double>(), 0, 1e-6);
    EXPECT_LT(j["speed"][b].get<double>(), 1e-3);
  }
  // The true corners: a cube of edge a (volume a^3) centred on body 0.
  EXPECT_NEAR(j["volume0"].get<double>(), std::pow(constructed::kCubeEdge, 3), 1e-12);
  for (const auto& p : j["cell0"])
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(std::abs(p[c].get<double>() - crystal.position[0][c]), constructed::kCubeEdge / 2, 1e-9);
}

TEST_F(RenderVtu, TiltedCubesCarryTheirColourAndAngle) {
  Snapshot s = constructed::randomLattice(3, 3, 2, 5);
  s.orientation[1] = Quat(Eigen::AngleAxisd(0.3, Vec3::UnitX()));  // tilted 0.3 rad about x
  s.velocity[2] = Vec3(3, 0, 4);
  writePackingVtu(dir_ / "packing.vtu", s, PackingFrame{"lattice", 0.1, "vibrate", std::nan("")});
  const nlohmann::json j = runPython(dir_, "import os; os.chdir('" + dir_.string() + "')\n" + kReadVtu);
  ASSERT_EQ(j["cells"], 18);
  EXPECT_TRUE(j["density"].is_null());  // an unknown density is NaN in the file
  EXPECT_NEAR(j["angle"][1].get<double>(), 0.3 * 180 / EIGEN_PI, 1e-6);
  EXPECT_NEAR(j["speed"][2].get<double>(), 5, 1e-12);
  for (int b = 0; b < 18; ++b) {
    const Vec3 rgb = analysis::ipfColor(s.orientation[b]);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(j["color"][b][c].get<double>(), 255 * rgb[c], 0.5 + 1e-9);
  }
  // No contacts: CN 0 everywhere.
  for (const auto& cn : j["cn"]) EXPECT_EQ(cn, 0);
}

TEST_F(RenderVtu, CollectionListsSnapshotsWithTheirTimes) {
  const Snapshot crystal = constructed::alignedCrystal(2, 2, 2);
  std::vector<PvdEntry> entries;
  for (int i = 0; i < 3; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "packing_%04d.vtu", i);
    writePackingVtu(dir_ / name, crystal, PackingFrame{"crystal", 0.1 * i, "vibrate", 0.5});
    entries.push_back({0.1 * i, name});
  }
  writePvd(dir_ / "packing.pvd", entries);
  // ParaView's path (its vtkPVDReader is not in VTK): the collection's DataSet elements give time and file,
  // each file opens with the XML reader and carries that time in its field data.
  const nlohmann::json j = runPython(dir_, "import os; os.chdir('" + dir_.string() + "')\n" + R"(
import json, vtk, xml.etree.ElementTree as ET
root = ET.parse("packing.pvd").getroot()
assert root.get("type") == "Collection"
times, cells, own = [], [], []
for d in root.find("Collection").findall("DataSet"):
  r = vtk.vtkXMLUnstructuredGridReader()
  r.SetFileName(d.get("file"))
  r.Update()
  times.append(float(d.get("timestep")))
  cells.append(r.GetOutput().GetNumberOfCells())
  own.append(r.GetOutput().GetFieldData().GetArray("time").GetValue(0))
print(json.dumps({"times": times, "cells": cells, "own": own}))
)");
  EXPECT_EQ(j["times"], nlohmann::json::parse("[0.0, 0.1, 0.2]"));
  EXPECT_EQ(j["cells"], nlohmann::json::parse("[8, 8, 8]"));
  EXPECT_EQ(j["own"], j["times"]);
}
