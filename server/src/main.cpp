// The cubepack executable: subcommands like git's (ARCHITECTURE.md, "The executable").
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>

#include "cubepack/app/commands.hpp"
#include "cubepack/io/job_config.hpp"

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
                                        "trajectory.csv) in the output folder");
  run->add_option("job", run_job, "The job file (JSON)")->required();
  run->add_option("--out,-o", run_out, "Output folder (default: runs/<name>-<YYYYmmdd-HHMMSS>/)");
  run->add_option("--threads,-t", run_threads, "OpenMP threads, overriding the job's \"threads\" (0: all cores)")
      ->check(CLI::NonNegativeNumber);

  std::string validate_job;
  auto* validate = app.add_subcommand("validate", "Check a job: print it with every default filled in (exit 0), "
                                                  "or its errors as 'field: message' on stderr (exit 2)");
  validate->add_option("job", validate_job, "The job file (JSON)")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }

  if (*run) {
    run_options.job = run_job;
    if (!run_out.empty()) run_options.out = run_out;
    if (run_threads >= 0) run_options.threads = run_threads;
    run_options.progress = ProgressMeter::styleFor(stderr);
    return runCommand(run_options, std::cout, std::cerr);
  }
  if (*validate) return validateCommand(validate_job, std::cout, std::cerr);
  return kExitBadInput;
}
