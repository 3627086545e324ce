#pragma once
// Runs a command (no shell) and collects what it printed and how it ended: the Slurm client calls the Slurm
// commands through it.
#include <string>
#include <vector>

namespace cubepack::cluster {

struct ProcessResult {
  int exit_code = -1;  ///< the command's exit code; 127 when it could not be started
  std::string out;     ///< its standard output
  std::string err;     ///< its standard error (or why it could not be started)
};

/// Run argv[0] (looked up on PATH) with the rest as arguments and wait for it.
[[nodiscard]] ProcessResult runProcess(const std::vector<std::string>& argv);

}  // namespace cubepack::cluster
