#pragma once
// A progress line for long runs: on a terminal one line rewritten in place with the percentage and the
// estimated time left, at most five times a second; elsewhere (logs, pipes) one line every 10 %.
#include <chrono>
#include <algorithm>
#include <cstdio>

namespace cubepack {

class ProgressMeter {
 public:
  enum class Style { Terminal, Lines, Silent };

  /// `total` steps to go, written to `out` (stderr as a rule).
  ProgressMeter(long total, Style style, std::FILE* out);

  /// The style that fits `out`: Terminal if it is a terminal, otherwise Lines.
  static Style styleFor(std::FILE* out);

  /// `done` steps of `total` taken, at simulated time `time` (s).
  void update(long done, double time);

  /// Write the last state reached and end the line; later calls do nothing. Call it also when a run fails,
  /// so that the error message starts on a line of its own.
  void finish();

 private:
  void print(bool final);

  long total_;
  Style style_;
  std::FILE* out_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
  int last_decile_ = 0;
  long done_ = 0;
  double time_ = 0;
  bool finished_ = false;
};

}  // namespace cubepack
