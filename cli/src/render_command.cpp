#include "cubepack/cli/render_command.hpp"

#include <cmath>
#include <exception>
#include <fstream>
#include <ostream>

#include <nlohmann/json.hpp>

#include "cubepack/cli/commands.hpp"
#include "cubepack/io/result_file.hpp"
#include "cubepack/render/packing_image.hpp"
#include "cubepack/render/png_bytes.hpp"
#include "cubepack/jobs/result_files.hpp"

namespace cubepack {

int renderCommand(const RenderCommandOptions& options, std::ostream& out, std::ostream& err) {
  const auto coloring = render::imageColoringFromName(options.color_by);
  if (!coloring) {
    err << "--color-by: expected \"orientation\" or \"cn\", not \"" << options.color_by << "\"\n";
    return kExitBadInput;
  }
  for (auto [name, value] : {std::pair{"--width", options.width}, std::pair{"--height", options.height}}) {
    if (value < 16 || value > 16384) {
      err << name << ": must lie in 16 .. 16384 pixels\n";
      return kExitBadInput;
    }
  }
  if (!std::filesystem::is_regular_file(options.result)) {
    err << options.result.string() << ": no such file\n";
    return kExitBadInput;
  }
  ResultFile result;
  try {
    result = readResultFile(options.result);
  } catch (const std::exception& e) {
    err << e.what() << "\n";
    return kExitBadInput;
  }

  render::PackingFrame frame;
  frame.time = result.snapshot.time;
  frame.phase = "done";
  try {
    frame.name = nlohmann::json::parse(result.job_json).value("name", "");
  } catch (const nlohmann::json::exception&) {
    // A job text that does not parse only costs the title its name.
  }
  // The density the job reported: summary.json's final density when it lies beside the result (the 10^6-point
  // measurement), else the last progress record's.
  for (auto r = result.series.rbegin(); r != result.series.rend(); ++r) {
    if (std::isfinite(r->density)) {
      frame.density = r->density;
      break;
    }
  }
  try {
    std::ifstream summary(options.result.parent_path() / result_file::kSummary);
    if (summary) {
      const nlohmann::json s = nlohmann::json::parse(summary);
      if (s.contains("final_density") && s["final_density"]["solid"].is_number())
        frame.density = s["final_density"]["solid"].get<double>();
    }
  } catch (const nlohmann::json::exception&) {
    // An unreadable summary leaves the record's density.
  }
  render::PackingImageSettings settings;
  settings.color_by = *coloring;
  settings.cut = options.cut;
  settings.hide_walls = options.hide_walls;
  settings.width = options.width;
  settings.height = options.height;
  const std::filesystem::path png = options.out.value_or(options.result.parent_path() / result_file::kPicture);
  try {
    render::writeBytes(png, render::packingPng(result.snapshot, frame, settings));
  } catch (const std::exception& e) {
    err << "render: " << e.what() << "\n";
    return kExitFailure;
  }
  out << png.string() << "\n";
  return kExitOk;
}

}  // namespace cubepack
