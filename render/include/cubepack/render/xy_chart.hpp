#pragma once
// A chart for people: curves or scattered points of y against x, with error bars and marker lines, drawn
// off-screen as a PNG (the studies' pictures: density against a varied parameter, structure against density).
#include <cstdint>
#include <string>
#include <vector>

namespace cubepack::render {

struct ChartSeries {
  std::string label;            ///< in the legend
  std::vector<double> x, y;     ///< points; a non-finite y is left out
  std::vector<double> y_error;  ///< empty, or one half-height of an error bar per point (NaN: no bar)
  bool line = true;             ///< join the points (in the order given); false: points only
  bool dashed = false;
  unsigned char rgb[3] = {31, 90, 180};
};

/// A vertical line across the chart at x, labelled (e.g. "RLP 0.591").
struct ChartMarker {
  std::string label;
  double x = 0;
  unsigned char rgb[3] = {120, 120, 120};
};

struct ChartSettings {
  std::string title;
  std::string x_label, y_label;
  std::vector<ChartMarker> markers;
  int width = 1280;   ///< (pixels)
  int height = 960;   ///< (pixels)
};

/// The i-th of a set of distinguishable colours (cycling).
void seriesColour(int i, unsigned char rgb[3]);

/// The chart as PNG bytes. Axis ranges fit the points, their error bars and the markers.
[[nodiscard]] std::vector<std::uint8_t> chartPng(const std::vector<ChartSeries>& series, const ChartSettings& settings);

}  // namespace cubepack::render
