#include "cubepack/jobs/progress_tracker.hpp"

#include <algorithm>
#include <cmath>

namespace cubepack {

namespace {

std::optional<double> finite(double v) { return std::isfinite(v) ? std::optional<double>(v) : std::nullopt; }

}  // namespace

void ProgressTracker::add(const ProgressRecord& r) {
  if (have_last_ && last_ == Phase::Pour && r.phase != Phase::Pour) {
    pour_end_ = r.time;
    progress_.loose_density = progress_.density;  // the last record of the pour
  }
  if (have_last_ && last_ == Phase::Vibrate && r.phase != Phase::Vibrate) vibration_end_ = r.time;
  if (r.phase == Phase::Vibrate && pour_end_ < 0) pour_end_ = r.time;
  if (r.phase == Phase::Relax && vibration_end_ < 0) vibration_end_ = r.time;
  have_last_ = true;
  last_ = r.phase;

  progress_.phase = phaseName(r.phase);
  progress_.time = r.time;
  progress_.density = finite(r.density);
  progress_.mean_cn = finite(r.mean_cn);
  ++progress_.records;

  // Pour and relax end on settling, at an unknown time: expect their shortest time until they run longer.
  const double pour = pour_end_ >= 0 ? pour_end_ : std::max(pour_min_, r.time);
  const double vibration_end = vibration_end_ >= 0 ? vibration_end_ : pour + vibration_;
  const double relax_so_far = r.phase == Phase::Relax ? r.time - vibration_end : 0;
  const double expected = vibration_end + std::max(relax_min_, relax_so_far);
  if (r.phase == Phase::Done) progress_.fraction = 1;
  else progress_.fraction = expected > 0 ? std::clamp(r.time / expected, 0.0, 0.999) : 0;
}

}  // namespace cubepack
