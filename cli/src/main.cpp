// The cubepack executable: subcommands like git's (docs/architecture.md, "The executable").
#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>
#include <string>

#include "cubepack/cli/commands.hpp"
#include "cubepack/cli/render_command.hpp"
#include "cubepack/jobs/job_config.hpp"
#include "cubepack/cli/serve_subcommand.hpp"
#include "cubepack/cli/study_command.hpp"

namespace {

/// Set by SIGTERM during `cubepack run`, by SIGTERM or SIGINT during `cubepack study`.
volatile std::sig_atomic_t stop_signalled = 0;

}  // namespace

int main(int argc, char** argv) {
  using namespace cubepack;
  CLI::App app{"cubepack: discrete element simulation of packings of cubical particles.\n"
               "Exit codes: 0 success, 2 bad input (the message names the field), 1 failure."};
  app.set_version_flag("--version", "cubepack " + std::string(cubepackVersion()), "Print the version and exit");
  app.require_subcommand(1);

  RunOptions run_options;
  std::string run_job, run_out;
  int run_threads = -1;
  auto* run = app.add_subcommand("run", "Run a job in the foreground; progress on stderr, outputs (job.json, "
                                        "trajectory.csv for explicit-body jobs; series.csv, summary.json, result.h5 for vibrated-packing jobs) in the output folder");
  std::string resume_dir;
  run->add_option("job", run_job, "The job file (JSON); not with --resume");
  run->add_option("--resume", resume_dir,
                  "Continue the vibrated-packing job in this output folder from its last checkpoint "
                  "(it ends with the same final state as an uninterrupted run)");
  run->add_option("--out,-o", run_out, "Output folder (default: runs/<name>-<YYYYmmdd-HHMMSS>/)");
  run->add_option("--threads,-t", run_threads, "OpenMP threads, overriding the job's \"threads\" (0: all cores)")
      ->check(CLI::NonNegativeNumber);
  run->add_flag("--pour-only", run_options.pour_only,
                "Stop at the end of the pour, leaving the loose packing in loose.h5 (a study's shared pour)");
  std::string pour_from;
  run->add_option("--pour-from", pour_from,
                  "Start from this loose.h5 of a pour-only run of the same pour instead of pouring (a study member)");

  std::string analyze_file;
  auto* analyze = app.add_subcommand("analyze", "Recompute the analysis of a result file (density, CN, RDF, order, "
                                                "contact types) and print it as JSON");
  analyze->add_option("result", analyze_file, "A result.h5 written by cubepack run")->required();

  std::string validate_job;
  auto* validate = app.add_subcommand("validate", "Check a job or a study: print it with every default filled in (exit 0), "
                                                  "or its errors as 'field: message' on stderr (exit 2)");
  validate->add_option("job", validate_job, "The job or study file (JSON)")->required();

  StudyCommandOptions study_options;
  std::string study_file, study_resume, study_out;
  auto* study = app.add_subcommand("study", "Run a study: a base job with fields varied and seeds, its members K at a "
                                            "time; rerun to go on after a stop (finished members are not rerun)");
  study->add_option("study", study_file, "The study file (JSON); not with --resume");
  study->add_option("--out,-o", study_out, "Output folder (default: runs/<study name>/)");
  study->add_option("--resume", study_resume, "Continue the study in this output folder");
  study->add_option("--parallel,-k", study_options.parallel, "Jobs at once (default: one per core)")
      ->check(CLI::Range(1, 1024));
  study->add_option("--threads,-t", study_options.threads, "OpenMP threads of each job (default 1)")
      ->check(CLI::Range(1, 1024));
  study->add_option("--max-study-members", study_options.max_members, "Most members (jobs) of the study")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  std::string study_executor = "local";
  study->add_option("--executor", study_executor,
                    "local: run the members here; slurm: submit the pours and the members as job arrays, then a "
                    "job that writes the tables (the folder must be seen by the nodes)")
      ->check(CLI::IsMember({"local", "slurm"}))
      ->capture_default_str();
  study->add_option("--partition", study_options.slurm_batch.partition, "slurm: the partition to submit to");
  study->add_option("--sbatch-option", study_options.slurm_batch.sbatch_options,
                    "slurm: an #SBATCH line for every job, e.g. --sbatch-option=--account=phys; repeatable")
      ->take_all();
  study->add_option("--slurm-setup", study_options.slurm_batch.setup_lines,
                    "slurm: a shell line each job runs first, e.g. \"module load hdf5\"; repeatable")
      ->take_all();
  study->add_option("--cubepack-path", study_options.slurm_batch.cubepack,
                    "slurm: the cubepack executable as the nodes see it (default: this one)");

  server::ServeOptions serve_options;
  auto* serve = addServeSubcommand(app, serve_options);
  RenderCommandOptions render_options;
  auto* render = app.add_subcommand("render", "Draw the final packing of a result file as a PNG (shaded cubes, "
                                              "colour legend, title)");
  render->add_option("result", render_options.result, "A result.h5 written by cubepack run")->required();
  render->add_option("--color-by", render_options.color_by, "orientation (inverse pole figure, default) or cn");
  render->add_flag("--cut", render_options.cut, "Leave out the half of the bed nearer the viewer, showing the interior");
  render->add_flag("--hide-walls", render_options.hide_walls, "Draw the container's floor only");
  render->add_option("--width", render_options.width, "Image width in pixels (1280)");
  render->add_option("--height", render_options.height, "Image height in pixels (960)");
  render->add_option("--out,-o", render_options.out, "The PNG (default: packing.png beside the result file)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }

  if (*run) {
    if (run_job.empty() == resume_dir.empty()) {
      std::cerr << "run: give a job file, or --resume DIR\n";
      return kExitBadInput;
    }
    run_options.job = run_job;
    if (!run_out.empty()) run_options.out = run_out;
    if (!resume_dir.empty()) {
      run_options.resume = true;
      run_options.out = resume_dir;
    }
    if (run_threads >= 0) run_options.threads = run_threads;
    if (!pour_from.empty()) run_options.pour_from = pour_from;
    // SIGTERM (scancel, preemption, a time limit) stops the job at its next step with a checkpoint.
    std::signal(SIGTERM, [](int) { stop_signalled = 1; });
    run_options.stop_requested = [] { return stop_signalled != 0; };
    run_options.progress = ProgressMeter::styleFor(stderr);
    return runCommand(run_options, std::cout, std::cerr);
  }
  if (*validate) return validateCommand(validate_job, std::cout, std::cerr);
  if (*analyze) return analyzeCommand(analyze_file, std::cout, std::cerr);
  if (*serve) return server::runServer(serve_options);
  if (*render) return renderCommand(render_options, std::cout, std::cerr);
  if (*study) {
    if (study_file.empty() == study_resume.empty()) {
      std::cerr << "study: give a study file, or --resume DIR\n";
      return kExitBadInput;
    }
    study_options.study = study_file;
    if (!study_out.empty()) study_options.out = study_out;
    if (!study_resume.empty()) {
      study_options.resume = true;
      study_options.out = study_resume;
    }
    study_options.progress = ProgressMeter::styleFor(stderr);
    study_options.slurm = study_executor == "slurm";
    // SIGTERM or Ctrl-C stops the running members at their next step with a checkpoint, and the study returns;
    // `cubepack study --resume` goes on from there instead of from the members' last periodic checkpoints.
    std::signal(SIGTERM, [](int) { stop_signalled = 1; });
    std::signal(SIGINT, [](int) { stop_signalled = 1; });
    study_options.stop_requested = [] { return stop_signalled != 0; };
    return studyCommand(study_options, std::cout, std::cerr);
  }
  return kExitBadInput;
}
