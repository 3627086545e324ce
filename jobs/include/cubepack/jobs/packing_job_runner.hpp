#pragma once
// Runs a vibrated-packing job (pour -> vibrate -> relax) and writes its outputs (docs/architecture.md, "A job's
// outputs"): job.json, series.csv as records come, checkpoint.h5 every few minutes of wall time, snapshots for
// ParaView (packing_snapshots.hpp), and at the end summary.json, result.h5, packing.vtu and the pictures. The CLI
// and the server both call it.
#include <filesystem>
#include <functional>
#include <optional>

#include <nlohmann/json.hpp>
#include <string>

#include "cubepack/analysis/packing_analysis.hpp"
#include "cubepack/jobs/job_config.hpp"
#include "cubepack/jobs/packing_result.hpp"
#include "cubepack/vibrated_packing.hpp"

namespace cubepack {

struct PackingRunOptions {
  std::filesystem::path out;          ///< the job's folder
  bool resume = false;                ///< continue from out/checkpoint.h5
  /// Called with every progress record, in order (also those re-read on resume, with `replayed` true).
  std::function<void(const ProgressRecord& record, bool replayed)> on_progress;
  /// Asked before every step; when true the runner writes a checkpoint and returns unfinished.
  std::function<bool()> stop_requested;
  /// Asked likewise; when true the runner returns at once, writes no checkpoint and removes the last one.
  std::function<bool()> cancel_requested;
  /// Stop at the end of the pour, leaving in loose.h5 the state to go on from (a pour shared by the jobs of a
  /// study that differ only in their vibration or relaxation).
  bool pour_only = false;
  /// Instead of pouring, go on from the end of such a pour (its loose.h5), whose job has the same pour.
  std::optional<std::filesystem::path> pour_from;
};

struct PackingRunOutcome {
  bool finished = false;              ///< false: stopped on request (resumable from the checkpoint), or poured
  std::optional<PackingResult> result;  ///< when finished
  bool poured = false;                ///< a pour_only run that has written its loose.h5
  bool cancelled = false;             ///< stopped by cancel_requested: nothing left to resume
};

/// The part of a filled job document (as job.json holds it, time step resolved) that decides its pour: two
/// jobs whose pour documents are equal pour the same loose packing, bit for bit.
[[nodiscard]] nlohmann::json pourDocument(nlohmann::json job_document);

/// Run the vibrated-packing job `config`: its filled-in JSON form goes to job.json (with the time step actually
/// used) and into the result files; its output section says what else is written. Throws SimulationError when
/// the state goes non-finite, std::runtime_error on file errors or a checkpoint of another job.
PackingRunOutcome runPackingJob(const JobConfig& config, const PackingRunOptions& options);

/// The settings the final and loose analyses use.
[[nodiscard]] analysis::AnalysisSettings jobAnalysisSettings(const PackingJob& job);

}  // namespace cubepack
