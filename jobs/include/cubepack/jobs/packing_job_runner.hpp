#pragma once
// Runs a vibrated-packing job (pour -> vibrate -> relax) and writes its outputs (docs/architecture.md, "A job's
// outputs"): job.json, series.csv as records come, checkpoint.h5 every few minutes of wall time, snapshots for
// ParaView (packing_snapshots.hpp), and at the end summary.json, result.h5, packing.vtu and the pictures. The CLI
// and the server both call it.
#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "cubepack/analysis/packing_analysis.hpp"
#include "cubepack/jobs/job_config.hpp"
#include "cubepack/vibrated_packing.hpp"

namespace cubepack {

struct PackingRunOptions {
  std::filesystem::path out;          ///< the job's folder
  bool resume = false;                ///< continue from out/checkpoint.h5
  OutputConfig output;                ///< the job's output section: checkpoints (checkpoint_every <= 0: none
                                      ///< but the last), snapshots and pictures
  /// Called with every progress record, in order (also those re-read on resume, with `replayed` true).
  std::function<void(const ProgressRecord& record, bool replayed)> on_progress;
  /// Asked between records; when true the runner writes a checkpoint and returns unfinished.
  std::function<bool()> stop_requested;
};

struct PackingRunOutcome {
  bool finished = false;              ///< false: stopped on request, resumable from the checkpoint
  nlohmann::json summary;             ///< summary.json, when finished
};

/// Run `job`, whose filled-in JSON form is `job_document`: it goes to job.json (with the time step actually
/// used) and into the result files. Throws SimulationError when the state goes non-finite, std::invalid_argument
/// for a job the engine cannot set up, std::runtime_error on file errors or a checkpoint of another job.
PackingRunOutcome runPackingJob(const PackingJob& job, const nlohmann::json& job_document,
                                const PackingRunOptions& options);

/// The settings the final and loose analyses use.
[[nodiscard]] analysis::AnalysisSettings jobAnalysisSettings(const PackingJob& job);

}  // namespace cubepack
