#pragma once
// A text file written beside its name and renamed over it, so that a kill mid-write leaves the old file whole
// (a study's tables are rewritten as its members finish, and read back after a stop).
#include <filesystem>
#include <string>

namespace cubepack {

/// Throws std::runtime_error naming the path when it cannot be written.
void writeTextAtomically(const std::filesystem::path& path, const std::string& text);

}  // namespace cubepack
