#include "cubepack/render/density_plot.hpp"

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "chart_scene.hpp"
#include "cubepack/render/render_service.hpp"

namespace cubepack::render {

namespace {

vtkSmartPointer<vtkTable> twoColumns(const std::vector<double>& x, const std::vector<double>& y, const char* name) {
  auto table = vtkSmartPointer<vtkTable>::New();
  vtkNew<vtkDoubleArray> xs, ys;
  xs->SetName("time (s)");
  ys->SetName(name);
  for (std::size_t i = 0; i < x.size(); ++i) {
    xs->InsertNextValue(x[i]);
    ys->InsertNextValue(y[i]);
  }
  table->AddColumn(xs);
  table->AddColumn(ys);
  return table;
}

struct Line {
  vtkSmartPointer<vtkTable> data;
  unsigned char rgb[3];
  float width;
  int pen;  ///< vtkPen line type
};

}  // namespace

std::vector<std::uint8_t> densityPlotPng(const std::vector<ProgressRecord>& series, const DensityPlotSettings& settings) {
  std::vector<double> t, rho;
  for (const ProgressRecord& r : series) {
    if (!std::isfinite(r.density)) continue;
    t.push_back(r.time);
    rho.push_back(r.density);
  }
  double lo = 0.4, hi = 0.7;
  if (!rho.empty()) {
    lo = *std::min_element(rho.begin(), rho.end());
    hi = *std::max_element(rho.begin(), rho.end());
  }
  for (double d : {settings.loose_density, settings.final_density})
    if (std::isfinite(d)) lo = std::min(lo, d), hi = std::max(hi, d);
  const double pad = std::max(0.02, 0.08 * (hi - lo));
  lo -= pad;
  hi += pad;
  const double t_end = series.empty() ? 1.0 : std::max(series.back().time, 1e-9);

  std::vector<Line> lines;
  lines.push_back({twoColumns(t, rho, "packing density"), {31, 90, 180}, 2.5f, vtkPen::SOLID_LINE});
  // The phase boundaries: the first record of each later phase.
  for (std::size_t i = 1; i < series.size(); ++i) {
    if (series[i].phase == series[i - 1].phase || series[i].phase == Phase::Done) continue;
    const std::string name = std::string(phaseName(series[i].phase)) + " starts";
    lines.push_back({twoColumns({series[i].time, series[i].time}, {lo, hi}, name.c_str()),
                     {120, 120, 120}, 1.5f, vtkPen::DASH_LINE});
  }
  char text[64];
  if (std::isfinite(settings.loose_density)) {
    std::snprintf(text, sizeof text, "loose %.3f (end of pour)", settings.loose_density);
    lines.push_back({twoColumns({0, t_end}, {settings.loose_density, settings.loose_density}, text),
                     {214, 120, 30}, 1.5f, vtkPen::DOT_LINE});
  }
  if (std::isfinite(settings.final_density)) {
    std::snprintf(text, sizeof text, "final %.3f", settings.final_density);
    lines.push_back({twoColumns({0, t_end}, {settings.final_density, settings.final_density}, text),
                     {40, 150, 60}, 1.5f, vtkPen::DOT_LINE});
  }
  const std::string title = (settings.name.empty() ? std::string() : settings.name + ": ") + "packing density";

  return RenderService::shared().renderPng(settings.width, settings.height, [&](vtkRenderWindow& window) {
    vtkNew<vtkRenderer> renderer;
    renderer->SetBackground(1, 1, 1);
    window.AddRenderer(renderer);
    vtkNew<vtkChartXY> chart;
    const int font = std::max(10, settings.height / 45);
    chart->SetTitle(title);
    chart->GetTitleProperties()->SetFontSize(font + 4);
    chart->GetTitleProperties()->SetColor(0.05, 0.05, 0.05);
    chart->SetShowLegend(true);
    chart->GetLegend()->SetLabelSize(font);
    chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
    chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::BOTTOM);
    for (const Line& line : lines) {
      vtkPlot* plot = chart->AddPlot(vtkChart::LINE);
      plot->SetInputData(line.data, 0, 1);
      plot->SetColor(line.rgb[0], line.rgb[1], line.rgb[2], 255);
      plot->SetWidth(line.width);
      plot->GetPen()->SetLineType(line.pen);
    }
    vtkAxis* x = chart->GetAxis(vtkAxis::BOTTOM);
    x->SetTitle("time (s)");
    x->SetBehavior(vtkAxis::FIXED);
    x->SetRange(0, t_end);
    vtkAxis* y = chart->GetAxis(vtkAxis::LEFT);
    y->SetTitle("packing density (-)");
    y->SetBehavior(vtkAxis::FIXED);
    y->SetRange(lo, hi);
    for (vtkAxis* axis : {x, y}) {
      axis->GetTitleProperties()->SetFontSize(font);
      axis->GetLabelProperties()->SetFontSize(font - 2);
    }
    showLaidOut(*chart, *renderer, window);
  });
}

}  // namespace cubepack::render
