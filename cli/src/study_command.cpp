#include "cubepack/cli/study_command.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <ostream>

#include "cubepack/cli/slurm_study.hpp"
#include "cubepack/jobs/exit_code.hpp"
#include "cubepack/jobs/study_runner.hpp"
#include "clock_text.hpp"

namespace cubepack {

namespace {

std::string fixed(double v, const char* format = "%.4f") {
  if (!std::isfinite(v)) return "-";
  char text[32];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

}  // namespace

int studyCommand(const StudyCommandOptions& options, std::ostream& out, std::ostream& err, std::FILE* progress_out) {
  StudyLimits limits;
  limits.max_members = options.max_members;
  // On one's own machine only the study's size is limited; the jobs' limits are the server's.
  limits.job.max_particles = std::numeric_limits<int>::max();
  limits.job.max_simulated_time = std::numeric_limits<double>::infinity();
  const auto file = options.resume && options.out ? *options.out / "study.json" : options.study;
  const StudyParse study = loadStudy(file, limits);
  if (!study.ok()) {
    for (const auto& e : study.errors) err << toString(e) << "\n";
    return kExitBadInput;
  }
  const auto folder = options.out ? *options.out : std::filesystem::path("runs") / study.config.name;
  if (options.slurm) {
    SlurmStudyOptions slurm{folder, options.parallel, options.threads, options.slurm_batch};
    if (slurm.batch.cubepack.empty()) slurm.batch.cubepack = std::filesystem::read_symlink("/proc/self/exe");
    return submitStudyToSlurm(study, slurm, out, err);
  }
  StudyRunOptions run;
  run.out = folder;
  run.parallel = options.parallel;
  run.threads = options.threads;
  run.stop_requested = options.stop_requested;
  bool line_open = false;
  int last_done = -1, last_pours_done = -1;
  run.on_progress = [&](const StudyProgress& p) {
    if (options.progress == ProgressMeter::Style::Silent || !progress_out) return;
    char line[256];
    std::snprintf(line, sizeof line, "study %s: %d/%d done, %d running, %d queued%s | pours %d/%d%s | %s elapsed%s%s",
                  study.config.name.c_str(), p.done, p.members, p.running, p.queued,
                  p.failed > 0 ? (", " + std::to_string(p.failed) + " failed").c_str() : "", p.pours_done, p.pours,
                  p.pours_running > 0 ? (", " + std::to_string(p.pours_running) + " pouring").c_str() : "",
                  clockText(p.elapsed).c_str(), p.eta >= 0 ? ", ~" : "", p.eta >= 0 ? (clockText(p.eta) + " left").c_str() : "");
    if (options.progress == ProgressMeter::Style::Terminal) {
      std::fprintf(progress_out, "\r\033[K%s", line);
      line_open = true;
    } else if (p.done + p.failed != last_done || p.pours_done != last_pours_done) {
      std::fprintf(progress_out, "%s\n", line);  // a log: a line when a member or a pour ends
    }
    last_done = p.done + p.failed;
    last_pours_done = p.pours_done;
    std::fflush(progress_out);
  };
  try {
    const StudyRunOutcome outcome = runStudy(study, run);
    if (line_open) std::fprintf(progress_out, "\n");
    const StudyConfig& config = study.config;
    const int loose = memberQuantity("loose_density"), final_density = memberQuantity("final_density"), p4 = memberQuantity("p4");
    out << "study " << config.name << ": " << outcome.rows.size() << " members";
    int failed = 0;
    for (const auto& r : outcome.rows) failed += r.status == MemberStatus::Failed;
    if (failed) out << ", " << failed << " failed (see members.csv)";
    out << "\n";
    for (std::size_t k = 0; k < config.axes.size(); ++k) out << axisLabel(config, k) << "\t";
    out << "n\tloose\t+-\tfinal\t+-\tP4\n";
    for (const StudyPoint& p : outcome.summary.points) {
      for (const auto& v : p.values) out << (v.is_number() ? fixed(v.get<double>(), "%g") : v.dump()) << "\t";
      out << p.members << "\t" << fixed(p.mean[loose]) << "\t" << fixed(p.sd[loose]) << "\t" << fixed(p.mean[final_density])
          << "\t" << fixed(p.sd[final_density]) << "\t" << fixed(p.mean[p4], "%.3f") << "\n";
    }
    const StudySummary& s = outcome.summary;
    if (s.rlp) out << "RLP " << fixed(s.rlp->value) << " +- " << fixed(s.rlp->sd) << " (" << s.rlp->count << " pours)\n";
    if (s.rcp) out << "RCP " << fixed(s.rcp->value) << " +- " << fixed(s.rcp->sd) << " (point " << s.rcp->point << ")\n";
    else out << "RCP: none (" << s.rcp_missing << ")\n";
    out << "outputs in " << folder.string() << "/ (study.json, members.csv, summary.csv, summary.json, pictures; "
        << "members/ and pours/)\n";
    if (!outcome.finished) {
      err << "the study stopped before its end; run it again (or cubepack study --resume " << folder.string()
          << ") to go on\n";
      return kExitFailure;
    }
    return failed ? kExitFailure : kExitOk;
  } catch (const std::exception& e) {
    if (line_open) std::fprintf(progress_out, "\n");
    err << "error: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace cubepack
