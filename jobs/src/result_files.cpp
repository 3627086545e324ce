#include "cubepack/jobs/result_files.hpp"

#include <cctype>
#include <cstdio>

namespace cubepack::result_file {

const std::vector<std::string>& servedNames() {
  static const std::vector<std::string> names = {kJob,    kSeries,  kSummary,           kResult,   kVtu,
                                                 kPvd,    kPicture, kOrientationPicture, kCnPicture, kDensityPlot, kWallOrderPlot};
  return names;
}

std::string snapshotName(int index, std::string_view extension) {
  char name[32];
  std::snprintf(name, sizeof name, "packing_%04d.%.*s", index, static_cast<int>(extension.size()), extension.data());
  return name;
}

namespace {

bool isSnapshotName(std::string_view name) {
  // packing_[0-9]{4}.vtu
  constexpr std::string_view prefix = "packing_", suffix = ".vtu";
  if (name.size() != prefix.size() + 4 + suffix.size()) return false;
  if (name.substr(0, prefix.size()) != prefix || name.substr(prefix.size() + 4) != suffix) return false;
  for (const char c : name.substr(prefix.size(), 4))
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

}  // namespace

bool isServed(std::string_view name) {
  for (const auto& known : servedNames())
    if (name == known) return true;
  return isSnapshotName(name);
}

}  // namespace cubepack::result_file
