#pragma once
// Packing density against time for a job: the progress records' densities, the starts of the vibration and of
// the relaxation marked, the loose (end of pour) and final densities annotated.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "cubepack/vibrated_packing.hpp"

namespace cubepack::render {

struct DensityPlotSettings {
  std::string name;                                                 ///< the job's name, in the title
  double loose_density = std::numeric_limits<double>::quiet_NaN();  ///< after the pour (-); NaN: not marked
  double final_density = std::numeric_limits<double>::quiet_NaN();  ///< at the end (-); NaN: not marked
  int width = 1280;                                                 ///< (pixels)
  int height = 960;                                                 ///< (pixels)
};

/// The plot as PNG bytes; records whose density is not finite (an empty sampling region) are left out.
[[nodiscard]] std::vector<std::uint8_t> densityPlotPng(const std::vector<ProgressRecord>& series,
                                                       const DensityPlotSettings& settings);

}  // namespace cubepack::render
