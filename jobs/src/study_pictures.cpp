#include "cubepack/jobs/study_pictures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "cubepack/render/png_bytes.hpp"
#include "cubepack/render/xy_chart.hpp"

namespace cubepack {

namespace {

std::string fixed(double v, const char* format = "%.3f") {
  char text[32];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

std::vector<render::ChartMarker> packingMarkers(const StudySummary& summary) {
  std::vector<render::ChartMarker> markers;
  if (summary.rlp) {
    render::ChartMarker m{"RLP " + fixed(summary.rlp->value), summary.rlp->value, {214, 120, 30}};
    markers.push_back(m);
  }
  if (summary.rcp) {
    render::ChartMarker m{"RCP " + fixed(summary.rcp->value), summary.rcp->value, {200, 40, 40}};
    markers.push_back(m);
  }
  return markers;
}

}  // namespace

std::vector<std::string> writeStudyPictures(const std::filesystem::path& folder, const StudyParse& study,
                                            const std::vector<MemberRow>& rows, const StudySummary& summary) {
  std::vector<std::string> written;
  const StudyConfig& config = study.config;
  const int loose = memberQuantity("loose_density"), final_density = memberQuantity("final_density");

  // Density against each numeric axis; one curve per combination of the other axes' values. Zipped axes change
  // together, point by point: there only a non-numeric one (a method, say) splits the points into curves, the
  // numeric ones (a box's depth and count beside its width) go along the curve.
  std::vector<bool> numeric;
  for (const StudyAxis& axis : config.axes)
    numeric.push_back(std::all_of(axis.values.begin(), axis.values.end(),
                                  [](const nlohmann::json& v) { return v.is_number(); }));
  for (std::size_t k = 0; k < config.axes.size(); ++k) {
    if (!numeric[k]) continue;
    std::map<std::string, std::vector<const StudyPoint*>> curves;
    for (const StudyPoint& p : summary.points) {
      std::string others;
      for (std::size_t o = 0; o < config.axes.size(); ++o) {
        if (o == k || (config.zip && numeric[o])) continue;
        others += (others.empty() ? "" : ", ") + axisLabel(config, o) + " " + studyValueText(p.values[o]);
      }
      curves[others].push_back(&p);
    }
    std::vector<render::ChartSeries> series;
    int colour = 0;
    for (const auto& [others, points] : curves) {
      for (const int q : {final_density, loose}) {
        render::ChartSeries s;
        s.label = std::string(q == loose ? "loose" : "final") + (others.empty() ? "" : " (" + others + ")");
        for (const StudyPoint* p : points) {
          s.x.push_back(p->values[k].get<double>());
          s.y.push_back(p->mean[q]);
          s.y_error.push_back(p->sd[q]);
        }
        s.dashed = q == loose;
        render::seriesColour(2 * colour + (q == loose), s.rgb);
        series.push_back(std::move(s));
      }
      ++colour;
    }
    render::ChartSettings chart;
    chart.title = config.name + ": packing density against " + axisLabel(config, k) + " (mean +- sd over seeds)";
    chart.x_label = config.axes[k].field;
    chart.y_label = "packing density, true cubes (-)";
    const std::string name = "density_vs_" + axisLabel(config, k) + ".png";
    render::writeBytes(folder / name, render::chartPng(series, chart));
    written.push_back(name);
  }

  // Structure against density over every finished member, the random packings marked.
  const struct {
    const char* quantity;
    const char* file;
    const char* label;
  } structures[] = {{"mean_cn", "cn_vs_density.png", "mean coordination number (-)"},
                    {"p4", "p4_vs_density.png", "cubatic order P4 (-)"},
                    {"face_face", "face_face_vs_density.png", "face-face fraction of contacts (-)"},
                    {"side_aligned", "wall_order_vs_density.png",
                     "fraction of the cubes within a of a side wall lying with a face on it (-)"}};
  for (const auto& st : structures) {
    const int q = memberQuantity(st.quantity);
    render::ChartSeries members;
    members.label = "members (final packing)";
    members.line = false;
    render::ChartSeries pours;
    pours.label = "loose packings";
    pours.line = false;
    render::seriesColour(1, pours.rgb);
    for (const MemberRow& r : rows) {
      if (r.status != MemberStatus::Done) continue;
      members.x.push_back(r.quantities[final_density]);
      members.y.push_back(r.quantities[q]);
    }
    std::vector<render::ChartSeries> series{members};
    if (std::string(st.quantity) == "p4") {
      // The random baseline: the pour's own P4 plus what as many random cubes may show (p4_random).
      render::ChartSeries baseline;
      baseline.label = "random baseline (the pour's P4 + " + fixed(kP4RandomBand, "%.1f") + " sd)";
      baseline.line = false;
      render::seriesColour(7, baseline.rgb);
      for (const MemberRow& r : rows) {
        if (r.status != MemberStatus::Done) continue;
        baseline.x.push_back(r.quantities[final_density]);
        baseline.y.push_back(r.quantities[memberQuantity("p4_random")]);
      }
      series.push_back(baseline);
    }
    render::ChartSettings chart;
    chart.title = config.name + ": " + st.label + " against density";
    chart.x_label = "final packing density, true cubes (-)";
    chart.y_label = st.label;
    chart.markers = packingMarkers(summary);
    render::writeBytes(folder / st.file, render::chartPng(series, chart));
    written.push_back(st.file);
  }
  return written;
}

}  // namespace cubepack
