#include "cubepack/render/xy_chart.hpp"

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotLine.h>
#include <vtkPlotPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "chart_scene.hpp"
#include "cubepack/render/render_service.hpp"

namespace cubepack::render {

namespace {

vtkSmartPointer<vtkTable> table(const std::vector<double>& x, const std::vector<double>& y, const std::string& name) {
  auto t = vtkSmartPointer<vtkTable>::New();
  vtkNew<vtkDoubleArray> xs, ys;
  xs->SetName("x");
  ys->SetName(name.c_str());
  for (std::size_t i = 0; i < x.size(); ++i) {
    xs->InsertNextValue(x[i]);
    ys->InsertNextValue(y[i]);
  }
  t->AddColumn(xs);
  t->AddColumn(ys);
  return t;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  /// Padded by a fraction of the span (or of the value, for a single one).
  void pad(double fraction) {
    if (!(lo <= hi)) lo = 0, hi = 1;
    const double span = hi - lo > 0 ? hi - lo : std::max(std::abs(hi), 1e-12);
    lo -= fraction * span;
    hi += fraction * span;
  }
};

/// The title in lines that fit the chart's width (about 0.6 of the font size a character): broken after ": "
/// where one comes late enough, else at the last space that fits.
std::string wrappedTitle(const std::string& title, int width, int font) {
  const std::size_t fits = static_cast<std::size_t>(std::max(20, static_cast<int>(width / (0.6 * font))));
  std::string out, rest = title;
  while (rest.size() > fits) {
    std::size_t cut = rest.rfind(": ", fits);
    if (cut != std::string::npos && cut > fits / 3) {
      cut += 1;  // keep the colon on the first line
    } else {
      cut = rest.rfind(' ', fits);
      if (cut == std::string::npos || cut == 0) break;
    }
    out += rest.substr(0, cut) + "\n";
    const std::size_t next = rest.find_first_not_of(' ', cut);
    rest = next == std::string::npos ? std::string() : rest.substr(next);
  }
  return out + rest;
}

}  // namespace

void seriesColour(int i, unsigned char rgb[3]) {
  static const unsigned char palette[][3] = {{31, 90, 180},  {214, 120, 30}, {40, 150, 60},  {200, 40, 40},
                                             {130, 80, 180}, {140, 90, 70},  {220, 100, 170}, {100, 100, 100}};
  const auto& c = palette[static_cast<std::size_t>(i) % (sizeof palette / sizeof palette[0])];
  std::copy(c, c + 3, rgb);
}

std::vector<std::uint8_t> chartPng(const std::vector<ChartSeries>& series, const ChartSettings& settings) {
  // Drop the points without a value, keeping x, y and errors together.
  std::vector<ChartSeries> shown;
  Range xr, yr;
  for (const ChartSeries& s : series) {
    ChartSeries kept = s;
    kept.x.clear(), kept.y.clear(), kept.y_error.clear();
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const double e = i < s.y_error.size() && std::isfinite(s.y_error[i]) ? s.y_error[i] : 0;
      kept.x.push_back(s.x[i]);
      kept.y.push_back(s.y[i]);
      kept.y_error.push_back(e);
      xr.add(s.x[i]);
      yr.add(s.y[i] - e);
      yr.add(s.y[i] + e);
    }
    if (!kept.x.empty()) shown.push_back(std::move(kept));
  }
  for (const ChartMarker& m : settings.markers) xr.add(m.x);
  xr.pad(0.06);
  yr.pad(0.1);

  return RenderService::shared().renderPng(settings.width, settings.height, [&](vtkRenderWindow& window) {
    vtkNew<vtkRenderer> renderer;
    renderer->SetBackground(1, 1, 1);
    window.AddRenderer(renderer);
    vtkNew<vtkChartXY> chart;
    const int font = std::max(10, settings.height / 45);
    chart->SetTitle(wrappedTitle(settings.title, settings.width, font + 4));
    chart->GetTitleProperties()->SetFontSize(font + 4);
    chart->GetTitleProperties()->SetColor(0.05, 0.05, 0.05);
    chart->SetShowLegend(true);
    chart->GetLegend()->SetLabelSize(font);
    chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
    chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::BOTTOM);
    for (const ChartSeries& s : shown) {
      // A line needs two points (VTK reports an error for fewer): a series of one point is its marker.
      const bool line = s.line && s.x.size() >= 2;
      vtkPlot* plot = chart->AddPlot(line ? vtkChart::LINE : vtkChart::POINTS);
      plot->SetInputData(table(s.x, s.y, s.label), 0, 1);
      plot->SetColor(s.rgb[0], s.rgb[1], s.rgb[2], 255);
      plot->SetWidth(line ? 2.5f : 1.0f);
      if (s.dashed) plot->GetPen()->SetLineType(vtkPen::DASH_LINE);
      if (auto* points = vtkPlotPoints::SafeDownCast(plot)) {
        points->SetMarkerStyle(vtkPlotPoints::CIRCLE);
        points->SetMarkerSize(std::max(6.0f, settings.height / 110.0f));
      }
      // Error bars: one segment per point, drawn as pairs of points of an unjoined line.
      std::vector<double> bx, by;
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (!(s.y_error[i] > 0)) continue;
        bx.insert(bx.end(), {s.x[i], s.x[i]});
        by.insert(by.end(), {s.y[i] - s.y_error[i], s.y[i] + s.y_error[i]});
      }
      if (!bx.empty()) {
        auto* bars = vtkPlotLine::SafeDownCast(chart->AddPlot(vtkChart::LINE));
        bars->SetInputData(table(bx, by, s.label + " +- sd"), 0, 1);
        bars->SetPolyLine(false);
        bars->SetColor(s.rgb[0], s.rgb[1], s.rgb[2], 255);
        bars->SetWidth(1.5f);
        bars->SetLabel("");
        bars->SetLegendVisibility(false);
      }
    }
    for (const ChartMarker& m : settings.markers) {
      vtkPlot* plot = chart->AddPlot(vtkChart::LINE);
      plot->SetInputData(table({m.x, m.x}, {yr.lo, yr.hi}, m.label), 0, 1);
      plot->SetColor(m.rgb[0], m.rgb[1], m.rgb[2], 255);
      plot->SetWidth(1.5f);
      plot->GetPen()->SetLineType(vtkPen::DOT_LINE);
    }
    vtkAxis* x = chart->GetAxis(vtkAxis::BOTTOM);
    x->SetTitle(settings.x_label);
    x->SetBehavior(vtkAxis::FIXED);
    x->SetRange(xr.lo, xr.hi);
    vtkAxis* y = chart->GetAxis(vtkAxis::LEFT);
    y->SetTitle(settings.y_label);
    y->SetBehavior(vtkAxis::FIXED);
    y->SetRange(yr.lo, yr.hi);
    for (vtkAxis* axis : {x, y}) {
      axis->GetTitleProperties()->SetFontSize(font);
      axis->GetLabelProperties()->SetFontSize(font - 2);
    }
    showLaidOut(*chart, *renderer, window);
  });
}

}  // namespace cubepack::render
