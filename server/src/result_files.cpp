#include "cubepack/server/result_files.hpp"

#include <cctype>

namespace cubepack::server {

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

std::string typeOf(std::string_view name) {
  const auto dot = name.rfind('.');
  const std::string_view ext = dot == std::string_view::npos ? "" : name.substr(dot);
  if (ext == ".json") return "application/json; charset=utf-8";
  if (ext == ".csv") return "text/csv; charset=utf-8";
  if (ext == ".h5") return "application/x-hdf5";
  if (ext == ".png") return "image/png";
  return "application/xml";  // .vtu, .pvd
}

}  // namespace

const std::vector<std::string>& resultFileNames() {
  static const std::vector<std::string> names = {
      "job.json",    "series.csv",  "summary.json",           "result.h5",    "packing.vtu",
      "packing.pvd", "packing.png", "packing_orientation.png", "packing_cn.png", "density.png"};
  return names;
}

std::optional<std::string> resultFileType(std::string_view name) {
  for (const auto& known : resultFileNames())
    if (name == known) return typeOf(name);
  if (isSnapshotName(name)) return typeOf(name);
  return std::nullopt;
}

}  // namespace cubepack::server
