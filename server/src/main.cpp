// The cubepack executable: subcommands like git's (docs/architecture.md, "The executable").
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>

#include "cubepack/app/commands.hpp"
#include "cubepack/io/job_config.hpp"
#include "cubepack/server/serve_command.hpp"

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

  std::string analyze_file;
  auto* analyze = app.add_subcommand("analyze", "Recompute the analysis of a result file (density, CN, RDF, order, "
                                                "contact types) and print it as JSON");
  analyze->add_option("result", analyze_file, "A result.h5 written by cubepack run")->required();

  std::string validate_job;
  auto* validate = app.add_subcommand("validate", "Check a job: print it with every default filled in (exit 0), "
                                                  "or its errors as 'field: message' on stderr (exit 2)");
  validate->add_option("job", validate_job, "The job file (JSON)")->required();

  server::ServeOptions serve_options;
  auto* serve = server::addServeSubcommand(app, serve_options);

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
    run_options.progress = ProgressMeter::styleFor(stderr);
    return runCommand(run_options, std::cout, std::cerr);
  }
  if (*validate) return validateCommand(validate_job, std::cout, std::cerr);
  if (*analyze) return analyzeCommand(analyze_file, std::cout, std::cerr);
  if (*serve) return server::serveCommand(serve_options);
  return kExitBadInput;
}
