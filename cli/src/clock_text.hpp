#pragma once
// A span of wall time as the progress lines print it: "42s", "3m05s", "1h02m"; "?" when unknown (negative or
// not finite).
#include <cmath>
#include <cstdio>
#include <string>

namespace cubepack {

[[nodiscard]] inline std::string clockText(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  char text[32];
  const long s = std::lround(seconds);
  if (s >= 3600) std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  else if (s >= 60) std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(text, sizeof text, "%lds", s);
  return text;
}

}  // namespace cubepack
