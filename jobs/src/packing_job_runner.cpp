#include "cubepack/jobs/packing_job_runner.hpp"

#include <chrono>
#include <fstream>
#include <optional>
#include <stdexcept>

#include "cubepack/jobs/atomic_file.hpp"
#include "cubepack/jobs/packing_snapshots.hpp"
#include "cubepack/io/checkpoint_file.hpp"
#include "cubepack/jobs/job_config.hpp"
#include "cubepack/io/result_file.hpp"
#include "cubepack/io/series_csv.hpp"
#include "cubepack/jobs/summary_json.hpp"
#include "cubepack/jobs/result_files.hpp"

namespace cubepack {

namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

nlohmann::json pourDocument(nlohmann::json job) {
  for (const char* key : {"name", "version", "threads", "vibration", "relax"}) job.erase(key);
  if (job.contains("output")) {
    const nlohmann::json output = job["output"];
    job["output"] = nlohmann::json::object();
    for (const char* key : {"progress_every", "probe_samples"})
      if (output.contains(key)) job["output"][key] = output[key];
  }
  return job;
}

analysis::AnalysisSettings jobAnalysisSettings(const PackingJob& job) {
  analysis::AnalysisSettings settings;
  settings.threads = job.simulation.threads;
  settings.density.seed = job.seed;
  return settings;
}

PackingRunOutcome runPackingJob(const JobConfig& config, const PackingRunOptions& options) {
  const PackingJobConfig& packing_config = config.packing();
  const OutputConfig& output = packing_config.output;
  std::filesystem::create_directories(options.out);
  const auto checkpoint_path = options.out / result_file::kCheckpoint;
  const auto loose_path = options.out / result_file::kLoose;
  const auto started = Clock::now();

  VibratedPacking packing(packing_config.job);
  nlohmann::json document = toJson(config);
  document["time_step"] = packing.job().simulation.time_step;  // "auto" resolved
  const std::string job_json = document.dump(2) + "\n";
  std::vector<ProgressRecord> series;
  double wall_before = 0;  // wall time of earlier sessions of a resumed job (s)
  std::optional<analysis::PackingAnalysis> loose;
  const analysis::AnalysisSettings settings = jobAnalysisSettings(packing.job());
  PackingSnapshots snapshots(options.out, config.name, output,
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
  } else if (options.pour_from) {
    // The end of a pour made for another job with the same pour: go on from it with this job's vibration.
    const ResultFile pour = readResultFile(*options.pour_from);
    if (!pour.checkpoint)
      throw std::runtime_error(options.pour_from->string() + " holds no state to go on from (not a pour's loose.h5)");
    if (pourDocument(nlohmann::json::parse(pour.job_json)) != pourDocument(document))
      throw std::runtime_error(options.pour_from->string() + " is the pour of a job with another pour");
    writeTextAtomically(options.out / result_file::kJob, job_json);
    ProtocolState protocol = pour.checkpoint->protocol;
    protocol.vibration_end = protocol.vibration_start + packing.job().vibration.duration();
    packing.restore(protocol, pour.checkpoint->dynamics);
    series = pour.checkpoint->series;
    loose = analysis::analyzePacking(pour.snapshot, settings);
    ResultFile loose_file;
    loose_file.job_json = job_json;
    loose_file.snapshot = pour.snapshot;
    writeResultFile(loose_path, loose_file, ResultAnalyses{std::nullopt, loose});
    snapshots.write(pour.snapshot, series.back());  // the loose packing's snapshot, as a pour of its own writes it
  } else {
    writeTextAtomically(options.out / result_file::kJob, job_json);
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
  // Asked before every step, so that a stop or a cancel takes effect within a step of any job's size.
  auto stop = [&] {
    return (options.stop_requested && options.stop_requested()) || (options.cancel_requested && options.cancel_requested());
  };
  while (!packing.done()) {
    const Phase before = packing.phase();
    const ProgressRecord previous = series.back();
    const std::optional<ProgressRecord> next = packing.advance(stop);
    if (!next) {
      csv.close();
      if (options.cancel_requested && options.cancel_requested()) {
        // Nothing will go on from here: no checkpoint is written, and the last one goes.
        std::filesystem::remove(checkpoint_path);
        return {false, std::nullopt, false, true};
      }
      checkpoint();
      return {false, {}};
    }
    const ProgressRecord& record = *next;
    series.push_back(record);
    csv.append(record);
    if (options.on_progress) options.on_progress(record, false);
    if (before == Phase::Pour && record.phase != Phase::Pour) {
      // The loose packing: the state at the end of the pour, kept and measured.
      const Snapshot snap = packing.snapshot();
      ResultFile loose_file;
      loose_file.job_json = job_json;
      loose_file.snapshot = snap;
      // A pour made to be shared keeps the state to go on from.
      if (options.pour_only)
        loose_file.checkpoint = Checkpoint{job_json, packing.protocolState(), packing.simulation().dynamicState(),
                                           series, runnerState()};
      loose = analysis::analyzePacking(snap, settings);
      writeResultFile(loose_path, loose_file, ResultAnalyses{std::nullopt, loose});  // atomic: a resume reads it
      if (options.pour_only) {
        csv.close();
        return {false, std::nullopt, true};
      }
    }
    if (snapshots.due(previous, record, packing.protocolState().vibration_start))
      snapshots.write(packing.snapshot(), record);
    const double every = output.checkpoint_every;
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

  PackingResult outcome;
  outcome.loose = *loose;
  outcome.final_packing = final_packing;
  outcome.series = series;
  outcome.wall_time = wall;
  outcome.steps = steps;
  outcome.element_sphere_steps_per_s = rate.element_sphere_steps_per_s;
  outcome.body_steps_per_s = rate.body_steps_per_s;
  outcome.max_overlap = packing.simulation().stats().max_overlap;
  outcome.max_overlap_fraction_of_a = outcome.max_overlap / final_packing.length_scale;
  outcome.time_step = packing.job().simulation.time_step;
  outcome.settle_timed_out = packing.protocolState().settle_timed_out;
  writeTextAtomically(options.out / result_file::kSummary, summaryJson(config.name, outcome).dump(2) + "\n");

  ResultFile result;
  result.job_json = job_json;
  result.snapshot = final_state;
  result.series = series;
  result.checkpoint = Checkpoint{job_json, packing.protocolState(), packing.simulation().dynamicState(), series, runnerState()};
  writeResultFile(options.out / result_file::kResult, result, ResultAnalyses{final_packing, loose});
  snapshots.writeFinal(final_state, series, *loose, final_packing);
  return {true, std::move(outcome)};
}

}  // namespace cubepack
