#include "cubepack/jobs/packing_job_runner.hpp"

#include <chrono>
#include <fstream>
#include <optional>
#include <stdexcept>

#include "cubepack/jobs/packing_snapshots.hpp"
#include "cubepack/io/checkpoint_file.hpp"
#include "cubepack/jobs/job_config.hpp"
#include "cubepack/io/result_file.hpp"
#include "cubepack/io/series_csv.hpp"
#include "cubepack/io/summary_json.hpp"
#include "cubepack/jobs/result_files.hpp"

namespace cubepack {

namespace {

using Clock = std::chrono::steady_clock;

void writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text << std::flush;  // a full disk shows here, not in the close that nobody checks
  if (!out) throw std::runtime_error("cannot write " + path.string());
}


}  // namespace

analysis::AnalysisSettings jobAnalysisSettings(const PackingJob& job) {
  analysis::AnalysisSettings settings;
  settings.threads = job.simulation.threads;
  settings.density.seed = job.seed;
  return settings;
}

PackingRunOutcome runPackingJob(const PackingJob& job, const nlohmann::json& job_document,
                                const PackingRunOptions& options) {
  std::filesystem::create_directories(options.out);
  const auto checkpoint_path = options.out / result_file::kCheckpoint;
  const auto loose_path = options.out / result_file::kLoose;
  const auto started = Clock::now();

  VibratedPacking packing(job);
  nlohmann::json document = job_document;
  document["time_step"] = packing.job().simulation.time_step;  // "auto" resolved
  const std::string job_json = document.dump(2) + "\n";
  std::vector<ProgressRecord> series;
  double wall_before = 0;  // wall time of earlier sessions of a resumed job (s)
  std::optional<analysis::PackingAnalysis> loose;
  const analysis::AnalysisSettings settings = jobAnalysisSettings(packing.job());
  PackingSnapshots snapshots(options.out, document.value("name", "job"), options.output,
                             packing.job().vibration.frequency);

  if (options.resume) {
    const Checkpoint checkpoint = readCheckpoint(checkpoint_path);
    // The thread count may change on resuming: results do not depend on it.
    auto withoutThreads = [](nlohmann::json j) {
      j.erase("threads");
      return j;
    };
    if (withoutThreads(nlohmann::json::parse(checkpoint.job_json)) != withoutThreads(document))
      throw std::runtime_error(checkpoint_path.string() + " belongs to another job (its job.json differs)");
    packing.restore(checkpoint.protocol, checkpoint.dynamics);
    series = checkpoint.series;
    snapshots.replay(series, packing.protocolState().vibration_start);
    const auto state = nlohmann::json::parse(checkpoint.runner_state);
    wall_before = state.value("wall_time", 0.0);
    if (std::filesystem::exists(loose_path))
      loose = analysis::analyzePacking(readResultFile(loose_path).snapshot, settings);
  } else {
    writeText(options.out / result_file::kJob, job_json);
    series.push_back(packing.probe());
  }
  SeriesCsvWriter csv(options.out / result_file::kSeries);
  for (const ProgressRecord& r : series) {
    csv.append(r);
    if (options.on_progress) options.on_progress(r, options.resume);
  }

  auto runnerState = [&] {
    nlohmann::json state;
    state["wall_time"] = wall_before + std::chrono::duration<double>(Clock::now() - started).count();
    state["steps"] = packing.simulation().stepCount();
    return state.dump();
  };
  auto checkpoint = [&] {
    writeCheckpoint(checkpoint_path, Checkpoint{job_json, packing.protocolState(), packing.simulation().dynamicState(),
                                                series, runnerState()});
  };

  auto last_checkpoint = Clock::now();
  const long first_step = packing.simulation().stepCount();
  while (!packing.done()) {
    if (options.stop_requested && options.stop_requested()) {
      checkpoint();
      return {false, {}};
    }
    const Phase before = packing.phase();
    const ProgressRecord previous = series.back();
    const ProgressRecord record = packing.advance();
    series.push_back(record);
    csv.append(record);
    if (options.on_progress) options.on_progress(record, false);
    if (before == Phase::Pour && record.phase != Phase::Pour) {
      // The loose packing: the state at the end of the pour, kept and measured.
      const Snapshot snap = packing.snapshot();
      ResultFile loose_file;
      loose_file.job_json = job_json;
      loose_file.snapshot = snap;
      loose = analysis::analyzePacking(snap, settings);
      // Written aside and renamed, so a kill mid-write never leaves a torn loose.h5 for a resume to read.
      auto loose_tmp = loose_path;
      loose_tmp += ".tmp";
      writeResultFile(loose_tmp, loose_file, ResultAnalyses{std::nullopt, loose});
      std::filesystem::rename(loose_tmp, loose_path);
    }
    if (snapshots.due(previous, record, packing.protocolState().vibration_start))
      snapshots.write(packing.snapshot(), record);
    const double every = options.output.checkpoint_every;
    if (every > 0 && std::chrono::duration<double>(Clock::now() - last_checkpoint).count() >= every) {
      checkpoint();
      last_checkpoint = Clock::now();
    }
  }
  csv.close();

  const Snapshot final_state = packing.snapshot();
  const analysis::PackingAnalysis final_packing = analysis::analyzePacking(final_state, settings);
  if (!loose) loose = final_packing;  // a job that never left the pour (cannot happen: Done follows Relax)
  const double wall = wall_before + std::chrono::duration<double>(Clock::now() - started).count();
  const long steps = packing.simulation().stepCount();
  // Throughput of this session's steps over this session's wall time (a resumed job's earlier sessions
  // are in `wall` but not here).
  const Throughput rate =
      throughput(final_state, steps - first_step, std::chrono::duration<double>(Clock::now() - started).count());

  SummaryInputs inputs;
  inputs.job_name = document.value("name", "job");
  inputs.loose = *loose;
  inputs.final_packing = final_packing;
  inputs.series = series;
  inputs.wall_time = wall;
  inputs.steps = steps;
  inputs.element_sphere_steps_per_s = rate.element_sphere_steps_per_s;
  inputs.body_steps_per_s = rate.body_steps_per_s;
  inputs.max_overlap = packing.simulation().stats().max_overlap;
  inputs.max_overlap_fraction_of_a = inputs.max_overlap / final_packing.length_scale;
  inputs.time_step = packing.job().simulation.time_step;
  inputs.settle_timed_out = packing.protocolState().settle_timed_out;
  const nlohmann::json summary = summaryJson(inputs);
  writeText(options.out / result_file::kSummary, summary.dump(2) + "\n");

  ResultFile result;
  result.job_json = job_json;
  result.snapshot = final_state;
  result.series = series;
  result.checkpoint = Checkpoint{job_json, packing.protocolState(), packing.simulation().dynamicState(), series, runnerState()};
  writeResultFile(options.out / result_file::kResult, result, ResultAnalyses{final_packing, loose});
  snapshots.writeFinal(final_state, series, *loose, final_packing);
  return {true, summary};
}

}  // namespace cubepack
