#include "cubepack/cli/packing_progress.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "clock_text.hpp"

namespace cubepack {

void PackingProgress::update(const ProgressRecord& r, double vibration_start, double vibration_end) {
  if (style_ == ProgressMeter::Style::Silent) return;
  const auto now = std::chrono::steady_clock::now();
  const bool phase_changed = first_ || r.phase != last_phase_;
  if (r.phase == Phase::Vibrate && (phase_changed || vibration_wall_start_ == decltype(now){}))
    vibration_wall_start_ = now;
  // ETA while vibrating, from the pace of the vibration so far (pour and relax end on settling: unknown).
  std::string eta = "?";
  double fraction = -1;
  if (r.phase == Phase::Vibrate && vibration_end > vibration_start) {
    fraction = (r.time - vibration_start) / (vibration_end - vibration_start);
    const double spent = std::chrono::duration<double>(now - vibration_wall_start_).count();
    if (fraction > 0.01) eta = clockText(spent * (1 - fraction) / fraction) + " + relax";
  }
  char line[256];
  std::snprintf(line, sizeof line, "[%-7s] t = %.4f s  density %.4f  CN %.2f  KE %.2e J%s%s  elapsed %s",
                phaseName(r.phase), r.time, r.density, r.mean_cn, r.kinetic_energy,
                fraction >= 0 ? ("  vibration " + std::to_string(int(100 * fraction)) + " %").c_str() : "",
                r.phase == Phase::Vibrate ? ("  ETA " + eta).c_str() : "",
                clockText(std::chrono::duration<double>(now - start_).count()).c_str());
  if (style_ == ProgressMeter::Style::Terminal) {
    if (phase_changed || now - last_print_ > std::chrono::milliseconds(200)) {
      std::fprintf(out_, "\r\033[K%s", line);
      std::fflush(out_);
      line_open_ = true;
      last_print_ = now;
    }
  } else {
    const int decile = fraction >= 0 ? int(10 * fraction) : -1;
    if (phase_changed || decile != last_decile_) {
      std::fprintf(out_, "%s\n", line);
      std::fflush(out_);
    }
    last_decile_ = decile;
  }
  last_phase_ = r.phase;
  first_ = false;
}

void PackingProgress::finish() {
  if (line_open_) std::fprintf(out_, "\n");
  line_open_ = false;
}

}  // namespace cubepack
