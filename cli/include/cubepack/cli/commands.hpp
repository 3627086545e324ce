#pragma once
// The subcommands of the cubepack executable, callable from tests. Each returns the process exit code.
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>

#include "cubepack/cli/progress_meter.hpp"
#include "cubepack/jobs/exit_code.hpp"

namespace cubepack {

struct RunOptions {
  std::filesystem::path job;                ///< the job file
  std::optional<std::filesystem::path> out; ///< output folder; default runs/<name>-<YYYYmmdd-HHMMSS>/
  std::optional<int> threads;               ///< overrides the job's "threads"
  bool resume = false;                      ///< continue the job in `out` from its checkpoint (job: out/job.json)
  bool pour_only = false;                   ///< stop at the end of the pour, leaving loose.h5 (a study's shared pour)
  std::optional<std::filesystem::path> pour_from;  ///< instead of pouring, start from this loose.h5 (a study member)
  /// Asked before every step; when true the job checkpoints and the command returns kExitStopped (SIGTERM).
  std::function<bool()> stop_requested;
  ProgressMeter::Style progress = ProgressMeter::Style::Silent;
};

/// `cubepack run`: messages on `out`, errors (`field: message`, one per line) and progress on `err`.
int runCommand(const RunOptions& options, std::ostream& out, std::ostream& err, std::FILE* progress_out = stderr);

/// `cubepack analyze`: recompute the analysis of a result.h5 and print it as JSON on `out`.
int analyzeCommand(const std::filesystem::path& result, std::ostream& out, std::ostream& err);

/// `cubepack validate`: the filled-in job as JSON on `out`, or the errors on `err`.
int validateCommand(const std::filesystem::path& job, std::ostream& out, std::ostream& err);

/// The default output folder of a job named `name`, started now: runs/<name>-<YYYYmmdd-HHMMSS>.
[[nodiscard]] std::filesystem::path defaultOutputFolder(const std::string& name);

}  // namespace cubepack
