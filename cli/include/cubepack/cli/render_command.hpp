#pragma once
// `cubepack render`: a picture of the final state in a result.h5, as `cubepack run` draws packing.png.
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>

namespace cubepack {

struct RenderCommandOptions {
  std::filesystem::path result;               ///< a result.h5 written by cubepack run
  std::string color_by = "orientation";       ///< "orientation" or "cn"
  bool cut = false;                           ///< show the interior: leave out the half nearer the viewer
  bool hide_walls = false;                    ///< draw the floor only
  int width = 1280;                           ///< (pixels)
  int height = 960;                           ///< (pixels)
  std::optional<std::filesystem::path> out;   ///< the PNG; default packing.png beside the result file
};

/// Draw the picture; the file written on `out`, errors on `err` naming the option or file. Returns the exit code.
int renderCommand(const RenderCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace cubepack
