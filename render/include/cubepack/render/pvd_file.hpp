#pragma once
// A ParaView data collection (.pvd): the list of snapshot files with their simulated times, so ParaView plays
// them as one time series. VTK has no writer for this small XML format, so it is written here.
#include <filesystem>
#include <string>
#include <vector>

namespace cubepack::render {

struct PvdEntry {
  double time = 0;    ///< simulated time (s)
  std::string file;   ///< file name, relative to the .pvd's folder
};

/// Write (or overwrite, aside and renamed) the collection, entries in the order given. Throws
/// std::runtime_error naming the path.
void writePvd(const std::filesystem::path& path, const std::vector<PvdEntry>& entries);

}  // namespace cubepack::render
