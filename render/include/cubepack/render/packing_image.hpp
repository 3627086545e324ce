#pragma once
// A picture of a packing for people: the cubes shaded in a three-quarter view of the bed, coloured by
// orientation (inverse pole figure of z, the same colour for orientations related by any of the cube's 24
// rotations, with the standard-triangle key) or by coordination number (with a discrete colour bar), under a
// title with the job's name, the time and the density. Drawn off-screen by the RenderService.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

#include "cubepack/render/packing_frame.hpp"
#include "cubepack/snapshot.hpp"

namespace cubepack::render {

enum class ImageColoring { Orientation, Coordination };

/// "orientation" or "cn".
[[nodiscard]] const char* imageColoringName(ImageColoring coloring);
/// The coloring named "orientation" or "cn"; nothing for any other name.
[[nodiscard]] std::optional<ImageColoring> imageColoringFromName(std::string_view name);

struct PackingImageSettings {
  ImageColoring color_by = ImageColoring::Orientation;
  bool cut = false;         ///< leave out the bodies in the half of the bed nearer the viewer, showing the interior
  bool hide_walls = false;  ///< draw neither the container's walls nor its outline (the floor stays)
  int width = 1280;         ///< (pixels)
  int height = 960;         ///< (pixels)
};

/// The picture as PNG bytes. Throws std::invalid_argument for a size outside 1..16384 pixels, std::runtime_error
/// when off-screen OpenGL is unavailable.
[[nodiscard]] std::vector<std::uint8_t> packingPng(const Snapshot& snapshot, const PackingFrame& frame,
                                                   const PackingImageSettings& settings = {});

}  // namespace cubepack::render
