#pragma once
// PNG images as bytes: written to files, and decoded to pixels (for checks of what was drawn).
#include <cstdint>
#include <filesystem>
#include <vector>

namespace cubepack::render {

/// 8-bit RGB pixels, rows from the top.
struct RgbImage {
  int width = 0;                     ///< (pixels)
  int height = 0;                    ///< (pixels)
  std::vector<std::uint8_t> pixels;  ///< width x height x 3

  const std::uint8_t* at(int x, int y) const { return &pixels[(static_cast<std::size_t>(y) * width + x) * 3]; }
};

/// Write (or overwrite, aside and renamed) the file. Throws std::runtime_error naming the path.
void writeBytes(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes);

/// Decode a PNG (RGB or RGBA; alpha dropped). Throws std::runtime_error when it is not a readable PNG.
[[nodiscard]] RgbImage decodePng(const std::vector<std::uint8_t>& png);

}  // namespace cubepack::render
