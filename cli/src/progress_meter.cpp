#include "cubepack/cli/progress_meter.hpp"

#include <unistd.h>

#include <cmath>

namespace cubepack {

ProgressMeter::ProgressMeter(long total, Style style, std::FILE* out)
    : total_(std::max(total, 1L)), style_(out ? style : Style::Silent), out_(out),
      start_(std::chrono::steady_clock::now()), last_print_(start_) {}

ProgressMeter::Style ProgressMeter::styleFor(std::FILE* out) {
  return isatty(fileno(out)) ? Style::Terminal : Style::Lines;
}

void ProgressMeter::update(long done, double time) {
  done_ = done;
  time_ = time;
  if (style_ == Style::Silent) return;
  if (style_ == Style::Terminal) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_print_ < std::chrono::milliseconds(200)) return;
    last_print_ = now;
    print(false);
  } else {
    const int decile = static_cast<int>(10 * done / total_);
    if (decile <= last_decile_) return;
    last_decile_ = decile;
    print(false);
  }
}

void ProgressMeter::finish() {
  if (style_ == Style::Silent || finished_) return;
  finished_ = true;
  if (style_ == Style::Terminal) {
    print(true);
  } else if (last_decile_ < 10) {
    // Lines: the last state, unless the 100 % line has been written already.
    print(true);
  }
}

void ProgressMeter::print(bool final) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double fraction = static_cast<double>(done_) / total_;
  char eta[32] = "";
  if (!final && done_ > 0 && done_ < total_) {
    const double left = elapsed * (1 - fraction) / fraction;
    if (left >= 3600) std::snprintf(eta, sizeof eta, "  ETA %dh%02dm", int(left / 3600), int(std::fmod(left, 3600) / 60));
    else if (left >= 60) std::snprintf(eta, sizeof eta, "  ETA %dm%02ds", int(left / 60), int(std::fmod(left, 60)));
    else std::snprintf(eta, sizeof eta, "  ETA %.0fs", left);
  } else if (final || done_ >= total_) {
    std::snprintf(eta, sizeof eta, "  %.1fs", elapsed);
  }
  const char* start = style_ == Style::Terminal ? "\r\033[K" : "";
  const char* end = style_ == Style::Terminal && !final ? "" : "\n";
  std::fprintf(out_, "%s%3.0f%%  step %ld/%ld  t = %.4g s%s%s", start, 100 * fraction, done_, total_, time_, eta, end);
  std::fflush(out_);
}

}  // namespace cubepack
