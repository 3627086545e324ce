#pragma once
// What the tests that drive the cubepack executable share: reading its output files and running it.
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cubepack/io/checkpoint_file.hpp"

namespace cli_support {

namespace fs = std::filesystem;

/// Exit code and output of one run of the executable.
struct Outcome {
  int code = -1;
  std::string out;
  std::string err;
};

inline std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

/// The comma-separated fields of a line.
inline std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string field; std::getline(in, field, ',');) out.push_back(field);
  return out;
}

/// A study's members.csv without its wall_time column, which no two runs share.
inline std::string withoutWallTime(const std::string& table) {
  const auto rows = lines(table);
  if (rows.empty()) return "";
  const auto header = fields(rows.front());
  const auto wall = std::find(header.begin(), header.end(), "wall_time") - header.begin();
  std::string out;
  for (const auto& row : rows) {
    if (row.empty()) continue;
    auto cells = fields(row);
    if (wall < static_cast<long>(cells.size())) cells.erase(cells.begin() + wall);
    for (const auto& cell : cells) out += cell + ",";
    out += "\n";
  }
  return out;
}

/// A job's summary.json without what depends on the wall clock.
inline nlohmann::json withoutTimings(nlohmann::json summary) {
  for (const char* key : {"wall_time_s", "element_sphere_steps_per_s", "body_steps_per_s"}) summary.erase(key);
  return summary;
}

/// The path in single quotes for the shell.
inline std::string quoted(const fs::path& path) {
  std::string out = path.string();
  out.insert(out.begin(), '\'');
  out.push_back('\'');
  return out;
}

/// Run `binary ARGS` in `dir` with `environment` ("NAME=value ...") set; its output goes to dir/stdout, dir/stderr.
inline Outcome runIn(const fs::path& dir, const fs::path& binary, const std::string& args,
                     const std::string& environment = "") {
  const std::string command = "cd " + quoted(dir) + " && " + environment + " " + quoted(binary) + " " + args + " > " +
                              quoted(dir / "stdout") + " 2> " + quoted(dir / "stderr");
  const int status = std::system(command.c_str());
  Outcome o;
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.out = readText(dir / "stdout");
  o.err = readText(dir / "stderr");
  return o;
}

/// The phase of the checkpoint in `folder`, or nothing while there is none (or it cannot be read yet).
inline std::optional<cubepack::Phase> checkpointPhase(const fs::path& folder) {
  if (!fs::exists(folder / "checkpoint.h5")) return std::nullopt;
  try {
    return cubepack::readCheckpoint(folder / "checkpoint.h5").protocol.phase;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace cli_support
