#include "cubepack/render/wall_order_plot.hpp"

#include <cmath>

#include "cubepack/render/xy_chart.hpp"

namespace cubepack::render {

namespace {

/// One quantity of a profile's layers against their distance in particle sizes; layers without cubes are left out.
ChartSeries layerSeries(const std::vector<analysis::WallOrderLayer>& layers, double a, bool p4, std::string label,
                        int colour, bool dashed) {
  ChartSeries s;
  s.label = std::move(label);
  for (const auto& layer : layers) {
    s.x.push_back(layer.distance / a);
    s.y.push_back(layer.cubes > 0 ? (p4 ? layer.p4 : layer.aligned) : std::nan(""));
  }
  s.dashed = dashed;
  seriesColour(colour, s.rgb);
  return s;
}

}  // namespace

std::vector<std::uint8_t> wallOrderPng(const analysis::WallOrderProfile& profile, double a, const std::string& name,
                                       int width, int height) {
  std::vector<ChartSeries> series;
  const double degrees = profile.alignment_angle * 180 / 3.14159265358979323846;
  char within[64];
  std::snprintf(within, sizeof within, "face within %.0f deg of", degrees);
  if (!profile.side.empty()) {
    series.push_back(layerSeries(profile.side, a, false, std::string(within) + " the side wall", 0, false));
    series.push_back(layerSeries(profile.side, a, true, "P4, from the side walls", 0, true));
  }
  series.push_back(layerSeries(profile.floor, a, false, std::string(within) + " the floor", 1, false));
  series.push_back(layerSeries(profile.floor, a, true, "P4, from the floor", 1, true));
  // What randomly oriented cubes give, across the distances drawn.
  double far = 0;
  for (const auto& s : series)
    for (double x : s.x) far = std::max(far, x);
  ChartSeries random;
  random.label = "aligned fraction of random orientations";
  random.x = {0, far};
  random.y = {analysis::randomAlignedFraction(profile.alignment_angle), analysis::randomAlignedFraction(profile.alignment_angle)};
  random.dashed = true;
  random.rgb[0] = random.rgb[1] = random.rgb[2] = 140;
  series.push_back(random);

  ChartSettings settings;
  settings.title = name + ": order against the distance from the walls";
  settings.x_label = "distance of the cube centres from the wall (particle sizes a)";
  settings.y_label = "fraction aligned with the wall, and P4 (-)";
  settings.width = width;
  settings.height = height;
  return chartPng(series, settings);
}

}  // namespace cubepack::render
