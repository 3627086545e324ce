#pragma once
// What `cubepack run` shows of a vibrated-packing job while it runs: on a terminal one line rewritten in
// place (phase, simulated time, packing density, coordination, ETA), elsewhere a plain line at each phase
// change and every 10 % of the vibration.
#include <chrono>
#include <cstdio>

#include "cubepack/cli/progress_meter.hpp"
#include "cubepack/vibrated_packing.hpp"

namespace cubepack {

class PackingProgress {
 public:
  PackingProgress(ProgressMeter::Style style, std::FILE* out) : style_(style), out_(out) {}
  /// A record; `vibration_end` is the time the vibration stops (s), < 0 while it is not known yet.
  void update(const ProgressRecord& r, double vibration_start, double vibration_end);
  void finish();

 private:
  ProgressMeter::Style style_;
  std::FILE* out_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_print_{};
  std::chrono::steady_clock::time_point vibration_wall_start_{};
  Phase last_phase_ = Phase::Pour;
  int last_decile_ = -1;
  bool line_open_ = false;
  bool first_ = true;
};

}  // namespace cubepack
