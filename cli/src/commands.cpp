#include "cubepack/cli/commands.hpp"

#include <cctype>
#include <ctime>
#include <ostream>

#include "cubepack/jobs/explicit_job_runner.hpp"
#include "cubepack/jobs/packing_job_runner.hpp"
#include "cubepack/cli/packing_progress.hpp"
#include "cubepack/jobs/job_config.hpp"
#include "cubepack/io/result_file.hpp"
#include "cubepack/io/summary_json.hpp"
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

int runPackingCommand(const JobConfig& config, const RunOptions& options, std::ostream& out, std::ostream& err,
                      std::FILE* progress_out) {
  PackingJob job;
  try {
    job = toPackingJob(config);
  } catch (const std::invalid_argument& e) {
    err << "vibration: " << e.what() << "\n";
    return kExitBadInput;
  }
  const auto folder = options.out ? *options.out : defaultOutputFolder(config.name);
  PackingProgress progress(options.progress, progress_out);
  double vibration_start = -1, vibration_end = -1;
  Phase last = Phase::Pour;
  PackingRunOptions run;
  run.out = folder;
  run.resume = options.resume;
  run.output = config.packing.output;
  run.on_progress = [&](const ProgressRecord& r, bool) {
    if (r.phase == Phase::Vibrate && last == Phase::Pour) {
      vibration_start = r.time;
      vibration_end = r.time + job.vibration.cycles / job.vibration.frequency;
    }
    last = r.phase;
    progress.update(r, vibration_start, vibration_end);
  };
  try {
    const PackingRunOutcome outcome = runPackingJob(job, toJson(config), run);
    progress.finish();
    const auto& s = outcome.summary;
    auto value = [](const nlohmann::json& j) { return j.is_number() ? j.get<double>() : std::nan(""); };
    out << "loose density " << number(value(s["loose_density"]["solid"])) << " (after pouring), final density "
        << number(value(s["final_density"]["solid"])) << " +- " << number(value(s["final_density"]["solid_error"]))
        << " (true cubes in the sampling region; sphere envelope " << number(value(s["final_density"]["envelope"]))
        << ")\n"
        << "mean CN " << number(value(s["coordination"]["mean_in_region"]), "%.2f") << ", P4 "
        << number(value(s["order"]["p4"]), "%.3f") << ", S2 " << number(value(s["order"]["s2"]), "%.3f") << "\n"
        << "outputs in " << folder.string()
        << "/ (job.json, series.csv, summary.json, result.h5, packing.vtu, packing.pvd, packing.png, density.png), "
        << number(value(s["wall_time_s"]), "%.0f") << " s wall time\n";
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
    const auto job = nlohmann::json::parse(file.job_json);
    analysis::AnalysisSettings settings;
    settings.density.seed = job.value("seed", 1);
    const analysis::PackingAnalysis a = analysis::analyzePacking(file.snapshot, settings);
    SummaryInputs inputs;
    inputs.job_name = job.value("name", "job");
    inputs.loose = a;
    inputs.final_packing = a;
    nlohmann::json summary = summaryJson(inputs);
    nlohmann::json report = {{"file", result.string()},
                             {"time", file.snapshot.time},
                             {"bodies", file.snapshot.bodyCount()},
                             {"density", summary["final_density"]},
                             {"bed_height", summary["bed_height"]},
                             {"coordination", summary["coordination"]},
                             {"rdf", summary["rdf"]},
                             {"order", summary["order"]},
                             {"contact_types", summary["contact_types"]},
                             {"units", summary["units"]}};
    out << report.dump(2) << "\n";
    return kExitOk;
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    return kExitFailure;
  }
}

int validateCommand(const std::filesystem::path& job, std::ostream& out, std::ostream& err) {
  const auto parse = loadJobConfig(job);
  if (!parse.ok()) {
    printErrors(parse.errors, err);
    return kExitBadInput;
  }
  if (parse.config.isPackingJob()) {
    try {
      (void)toPackingJob(parse.config);
    } catch (const std::invalid_argument& e) {
      err << "vibration: " << e.what() << "\n";
      return kExitBadInput;
    }
    out << toJsonText(parse.config);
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
  if (options.threads) config.threads = *options.threads;
  if (config.isPackingJob()) return runPackingCommand(config, options, out, err, progress_out);
  if (options.resume) {
    err << "--resume: only vibrated-packing jobs keep checkpoints\n";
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
