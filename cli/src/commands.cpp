#include "cubepack/cli/commands.hpp"

#include <cctype>
#include <ctime>
#include <fstream>
#include <ostream>

#include "cubepack/jobs/explicit_job_runner.hpp"
#include "cubepack/jobs/packing_job_runner.hpp"
#include "cubepack/cli/packing_progress.hpp"
#include "cubepack/jobs/job_config.hpp"
#include "cubepack/io/result_file.hpp"
#include "cubepack/jobs/job_cost.hpp"
#include "cubepack/jobs/study_config.hpp"
#include "cubepack/jobs/summary_json.hpp"
#include "cubepack/jobs/result_files.hpp"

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

namespace {

std::string number(double v, const char* format = "%.4f") {
  char text[64];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

std::string servedFileList() {
  std::string list;
  for (const auto& name : result_file::servedNames()) list += (list.empty() ? "" : ", ") + name;
  return list;
}

int runPackingCommand(const JobConfig& config, const RunOptions& options, std::ostream& out, std::ostream& err,
                      std::FILE* progress_out) {
  const PackingJob& job = config.packing().job;
  const auto folder = options.out ? *options.out : defaultOutputFolder(config.name);
  PackingProgress progress(options.progress, progress_out);
  double vibration_start = -1, vibration_end = -1;
  Phase last = Phase::Pour;
  PackingRunOptions run;
  run.out = folder;
  run.resume = options.resume;
  run.pour_only = options.pour_only;
  if (!options.resume) run.pour_from = options.pour_from;
  run.stop_requested = options.stop_requested;
  run.on_progress = [&](const ProgressRecord& r, bool) {
    if (r.phase == Phase::Vibrate && last == Phase::Pour) {
      vibration_start = r.time;
      vibration_end = r.time + job.vibration.duration();
    }
    last = r.phase;
    progress.update(r, vibration_start, vibration_end);
  };
  try {
    const PackingRunOutcome outcome = runPackingJob(config, run);
    progress.finish();
    if (outcome.poured) {
      out << "poured: the loose packing is in " << (folder / result_file::kLoose).string() << "\n";
      return kExitOk;
    }
    if (!outcome.finished) {
      out << "stopped: checkpoint written; go on with cubepack run --resume " << folder.string() << "\n";
      return kExitStopped;
    }
    const PackingResult& r = *outcome.result;
    const analysis::PackingAnalysis& f = r.final_packing;
    out << "loose density " << number(r.loose.density.solid) << " (after pouring), final density "
        << number(f.density.solid) << " +- " << number(f.density.solid_error)
        << " (true cubes in the sampling region; hull of the element spheres " << number(f.density.hull)
        << ", their union " << number(f.density.sphere_union) << ")\n"
        << "mean CN " << number(f.coordination.mean_in_region, "%.2f") << ", P4 " << number(f.orientation.p4, "%.3f")
        << ", S2 " << number(f.orientation.s2, "%.3f") << "\n"
        << "outputs in " << folder.string() << "/ (" << servedFileList() << "), " << number(r.wall_time, "%.0f")
        << " s wall time\n";
    return kExitOk;
  } catch (const SimulationError& e) {
    progress.finish();
    err << "error: " << e.what() << "\n";
    return kExitFailure;
  } catch (const std::invalid_argument& e) {
    progress.finish();
    err << "error: the job cannot be set up: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    progress.finish();
    err << "error: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace

int analyzeCommand(const std::filesystem::path& result, std::ostream& out, std::ostream& err) {
  try {
    const ResultFile file = readResultFile(result);
    const JobParse job = parseJobConfigText(file.job_json);
    analysis::AnalysisSettings settings;
    if (job.ok())
      settings.density.seed = job.config.isPackingJob() ? job.config.packing().job.seed : job.config.explicitBodies().seed;
    nlohmann::json report = packingAnalysisJson(analysis::analyzePacking(file.snapshot, settings));
    report["file"] = result.string();
    report["time"] = file.snapshot.time;
    report["bodies"] = file.snapshot.bodyCount();
    out << report.dump(2) << "\n";
    return kExitOk;
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    return kExitFailure;
  }
}

namespace {

std::string roughDuration(double s) {
  char text[32];
  if (s < 120) std::snprintf(text, sizeof text, "%.0f s", s);
  else if (s < 7200) std::snprintf(text, sizeof text, "%.0f min", s / 60);
  else if (s < 3 * 86400) std::snprintf(text, sizeof text, "%.1f h", s / 3600);
  else std::snprintf(text, sizeof text, "%.0f days", s / 86400);
  return text;
}

/// A study names the fields it varies; a job does not.
bool isStudyFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  const auto j = nlohmann::json::parse(in, nullptr, false);
  return j.is_object() && j.contains("vary");
}

/// What the job will cost, on `err` so that `out` stays the job.
void printEstimate(const PackingJobConfig& job, std::ostream& err) {
  const JobCost c = estimateCost(job);
  const double rate = measureThroughput(job);
  char text[512];
  std::snprintf(text, sizeof text,
                "estimate: %ld particles, %ld element spheres (%ld in the contact search), about %.2g GB of memory; "
                "time step %.3g s, %.3g s simulated at least (%.3g steps, %.3g sphere-steps): about %s on one "
                "core at %.3g sphere-steps/s (measured now on a small falling bed, so a lower bound)\n",
                c.bodies, c.element_spheres, c.surface_spheres, c.memory_bytes / 1e9, c.time_step, c.simulated_time,
                c.steps, c.sphere_steps, rate > 0 ? roughDuration(c.sphere_steps / rate).c_str() : "?", rate);
  err << text;
}

int validateStudy(const std::filesystem::path& path, std::ostream& out, std::ostream& err) {
  const StudyParse study = loadStudy(path);
  if (!study.ok()) {
    printErrors(study.errors, err);
    return kExitBadInput;
  }
  nlohmann::ordered_json j = toJson(study.config);
  j["members"] = nlohmann::ordered_json::array();
  for (const StudyMember& m : study.members) j["members"].push_back(m.name);
  out << j.dump(2) << "\n";
  return kExitOk;
}

}  // namespace

int validateCommand(const std::filesystem::path& job, std::ostream& out, std::ostream& err) {
  if (isStudyFile(job)) return validateStudy(job, out, err);
  const auto parse = loadJobConfig(job);
  if (!parse.ok()) {
    printErrors(parse.errors, err);
    return kExitBadInput;
  }
  if (parse.config.isPackingJob()) {
    out << toJsonText(parse.config);
    printEstimate(parse.config.packing(), err);
    return kExitOk;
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
  const auto parse = loadJobConfig(options.resume && options.out ? *options.out / result_file::kJob : options.job);
  if (!parse.ok()) {
    printErrors(parse.errors, err);
    return kExitBadInput;
  }
  JobConfig config = parse.config;
  if (options.threads) config.simulation().threads = *options.threads;
  if (config.isPackingJob()) return runPackingCommand(config, options, out, err, progress_out);
  if (options.resume || options.pour_only || options.pour_from) {
    err << (options.resume ? "--resume" : options.pour_only ? "--pour-only" : "--pour-from")
        << ": only vibrated-packing jobs keep checkpoints and pour\n";
    return kExitBadInput;
  }
  auto prepared = prepareExplicitJob(config);
  if (!prepared.job) {
    printErrors(prepared.errors, err);
    return kExitBadInput;
  }
  PreparedJob& job = *prepared.job;
  const auto folder = options.out ? *options.out : defaultOutputFolder(job.config.name);
  ProgressMeter progress(job.steps, options.progress, progress_out);
  try {
    const auto summary = runExplicitJob(job, folder, [&](long n, double t) { progress.update(n, t); });
    progress.finish();
    out << "wrote " << (folder / result_file::kJob).string() << " and " << (folder / result_file::kTrajectory).string() << ": "
        << summary.steps << " steps of " << job.config.simulation().time_step << " s, " << summary.records << " records, "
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
