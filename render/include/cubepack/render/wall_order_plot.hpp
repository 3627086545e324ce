#pragma once
// The order of a packing against the distance from its walls, as a chart (wall_order.png): the fraction of
// cubes with a face lying on the nearest side wall and on the floor, and their cubatic order P4, layer by layer
// (analysis/wall_order.hpp), with the fraction random orientations give for comparison.
#include <cstdint>
#include <string>
#include <vector>

#include "cubepack/analysis/wall_order.hpp"

namespace cubepack::render {

/// `name` titles the chart; distances are drawn in particle sizes `a` (m).
[[nodiscard]] std::vector<std::uint8_t> wallOrderPng(const analysis::WallOrderProfile& profile, double a,
                                                     const std::string& name, int width = 1280, int height = 960);

}  // namespace cubepack::render
