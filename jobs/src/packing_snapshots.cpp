#include "cubepack/jobs/packing_snapshots.hpp"

#include <cmath>
#include <cstdio>

#include "cubepack/render/density_plot.hpp"
#include "cubepack/render/wall_order_plot.hpp"
#include "cubepack/render/packing_image.hpp"
#include "cubepack/render/png_bytes.hpp"
#include "cubepack/render/vtu_file.hpp"
#include "cubepack/jobs/result_files.hpp"

namespace cubepack {

namespace {

render::PackingImageSettings colouredBy(const PictureOutput& png, render::ImageColoring coloring) {
  render::PackingImageSettings s = png.image;
  s.color_by = coloring;
  return s;
}

}  // namespace

PackingSnapshots::PackingSnapshots(std::filesystem::path folder, std::string name, const OutputConfig& output,
                                   double frequency)
    : folder_(std::move(folder)), name_(std::move(name)), output_(output), frequency_(frequency) {}

bool PackingSnapshots::due(const ProgressRecord& previous, const ProgressRecord& record, double vibration_start) const {
  if (previous.phase == Phase::Pour && record.phase != Phase::Pour) return true;  // the loose packing
  const int every = output_.snapshots_every_cycles;
  if (every <= 0 || vibration_start < 0 || frequency_ <= 0) return false;
  if (previous.phase != Phase::Vibrate && record.phase != Phase::Vibrate) return false;
  if (previous.phase == Phase::Pour) return false;
  // The record that first passes a multiple of `every` cycles since the vibration began.
  auto block = [&](double t) { return std::floor((t - vibration_start) * frequency_ / every + 1e-9); };
  return block(record.time) > block(previous.time) && block(record.time) >= 1;
}

void PackingSnapshots::replay(const std::vector<ProgressRecord>& series, double vibration_start) {
  entries_.clear();
  for (std::size_t i = 1; i < series.size(); ++i)
    if (due(series[i - 1], series[i], vibration_start))
      entries_.push_back({series[i].time, result_file::snapshotName(static_cast<int>(entries_.size()), "vtu")});
}

void PackingSnapshots::write(const Snapshot& state, const ProgressRecord& record) {
  const int index = static_cast<int>(entries_.size());
  const render::PackingFrame frame{name_, record.time, phaseName(record.phase), record.density};
  render::writePackingVtu(folder_ / result_file::snapshotName(index, "vtu"), state, frame);
  if (output_.png.snapshots)
    render::writeBytes(folder_ / result_file::snapshotName(index, "png"),
                       render::packingPng(state, frame, output_.png.image));
  entries_.push_back({record.time, result_file::snapshotName(index, "vtu")});
  render::writePvd(folder_ / result_file::kPvd, entries_);
}

void PackingSnapshots::writeFinal(const Snapshot& state, const std::vector<ProgressRecord>& series,
                                  const analysis::PackingAnalysis& loose, const analysis::PackingAnalysis& final_packing) {
  ProgressRecord last = series.empty() ? ProgressRecord{} : series.back();
  last.time = state.time;
  last.phase = Phase::Done;
  last.density = final_packing.density.solid;
  write(state, last);
  const render::PackingFrame frame{name_, state.time, phaseName(Phase::Done), final_packing.density.solid};
  render::writePackingVtu(folder_ / result_file::kVtu, state, frame);

  const auto orientation =
      render::packingPng(state, frame, colouredBy(output_.png, render::ImageColoring::Orientation));
  const auto cn = render::packingPng(state, frame, colouredBy(output_.png, render::ImageColoring::Coordination));
  render::writeBytes(folder_ / result_file::kOrientationPicture, orientation);
  render::writeBytes(folder_ / result_file::kCnPicture, cn);
  render::writeBytes(folder_ / result_file::kPicture,
                     output_.png.image.color_by == render::ImageColoring::Coordination ? cn : orientation);

  render::DensityPlotSettings plot;
  plot.name = name_;
  plot.loose_density = loose.density.solid;
  plot.final_density = final_packing.density.solid;
  plot.width = output_.png.image.width;
  plot.height = output_.png.image.height;
  render::writeBytes(folder_ / result_file::kDensityPlot, render::densityPlotPng(series, plot));
  render::writeBytes(folder_ / result_file::kWallOrderPlot,
                     render::wallOrderPng(final_packing.wall_order, final_packing.length_scale, name_, plot.width,
                                          plot.height));
}

}  // namespace cubepack
