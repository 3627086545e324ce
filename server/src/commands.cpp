#include "cubepack/app/commands.hpp"

#include <cctype>
#include <ctime>
#include <ostream>

#include "cubepack/app/explicit_job_runner.hpp"
#include "cubepack/io/job_config.hpp"

namespace cubepack {

namespace {

void printErrors(const std::vector<ConfigError>& errors, std::ostream& err) {
  for (const auto& e : errors) err << toString(e) << "\n";
}

}  // namespace

std::filesystem::path defaultOutputFolder(const std::string& name) {
  std::string safe;
  for (const char c : name) safe += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  if (safe.empty() || safe == "." || safe == "..") safe = "job";
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &local);
  return std::filesystem::path("runs") / (safe + "-" + stamp);
}

int validateCommand(const std::filesystem::path& job, std::ostream& out, std::ostream& err) {
  const auto parse = loadJobConfig(job);
  if (!parse.ok()) {
    printErrors(parse.errors, err);
    return kExitBadInput;
  }
  const auto prepared = prepareExplicitJob(parse.config);
  if (!prepared.job) {
    printErrors(prepared.errors, err);
    return kExitBadInput;
  }
  out << toJsonText(prepared.job->config);
  return kExitOk;
}

int runCommand(const RunOptions& options, std::ostream& out, std::ostream& err, std::FILE* progress_out) {
  const auto parse = loadJobConfig(options.job);
  if (!parse.ok()) {
    printErrors(parse.errors, err);
    return kExitBadInput;
  }
  JobConfig config = parse.config;
  if (options.threads) config.threads = *options.threads;
  auto prepared = prepareExplicitJob(config);
  if (!prepared.job) {
    printErrors(prepared.errors, err);
    return kExitBadInput;
  }
  PreparedJob& job = *prepared.job;
  const auto folder = options.out ? *options.out : defaultOutputFolder(job.config.name);
  ProgressMeter progress(job.steps, options.progress, progress_out);
  try {
    const auto summary = runExplicitJob(job, folder, &progress);
    progress.finish();
    out << "wrote " << (folder / "job.json").string() << " and " << (folder / "trajectory.csv").string() << ": "
        << summary.steps << " steps of " << *job.config.time_step << " s, " << summary.records << " records, "
        << summary.wall_time << " s wall time\n";
    return kExitOk;
  } catch (const SimulationError& e) {
    // The engine's message names the step and the body.
    progress.finish();
    err << "error: " << e.what() << "\n";
    return kExitFailure;
  } catch (const std::exception& e) {
    progress.finish();
    err << "error: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace cubepack
