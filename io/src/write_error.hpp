#pragma once
// The error of a text file that could not be written, with the system's reason (errno at the failure).
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace cubepack {

[[nodiscard]] inline std::runtime_error writeError(const std::filesystem::path& path) {
  return std::runtime_error("cannot write " + path.string() + ": " + std::strerror(errno));
}

}  // namespace cubepack
