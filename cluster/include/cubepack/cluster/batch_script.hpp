#pragma once
// The sbatch script a job (or a study's array of jobs) runs as on a node. Each task runs `cubepack run` of the
// job.json in its folder, or `cubepack run --resume` when the folder holds a checkpoint (a requeued task goes
// on from where it stopped), with its output appended to slurm.log in the folder. It records each attempt in
// the folder's exit record (see task_outcome.hpp). SIGTERM (scancel, preemption, the time limit) reaches
// cubepack, which checkpoints and exits 143; the script asks Slurm to requeue such a task with --requeue.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace cubepack::cluster {

/// What every script of a server (or a CLI study) shares.
struct BatchSettings {
  std::filesystem::path cubepack;            ///< the cubepack executable, as the nodes see it
  std::optional<std::string> partition;      ///< --partition
  std::vector<std::string> sbatch_options;   ///< more #SBATCH lines, e.g. "--account=phys" or "--time=2:00:00"
  std::vector<std::string> setup_lines;      ///< shell lines run first, e.g. "module load hdf5"
};

/// One task: a job folder holding job.json.
struct BatchTask {
  std::filesystem::path folder;
  bool pour_only = false;                           ///< a study's pour: stop at loose.h5
  std::optional<std::filesystem::path> pour_from;   ///< a study member: go on from its pour's loose.h5
};

/// The script for `tasks` (one: a plain job; more: array task i runs tasks[i]), each with `threads` CPUs
/// (0: a whole node to itself); Slurm's own output (before a task's folder is known) goes to `log_dir`.
[[nodiscard]] std::string batchScript(const BatchSettings& settings, const std::string& name,
                                      const std::vector<BatchTask>& tasks, int threads,
                                      const std::filesystem::path& log_dir);

/// The script of a study's last job (submitted to run after its members): `cubepack study --resume` of the
/// study's folder, which finds every member's result there and writes the study's tables and pictures.
[[nodiscard]] std::string collectScript(const BatchSettings& settings, const std::string& name,
                                        const std::filesystem::path& study_dir, const std::filesystem::path& log_dir);

/// sbatch's --array for n tasks, at most `at_once` running at a time (0: no limit): "--array=0-3%2".
[[nodiscard]] std::string arrayOption(std::size_t n, int at_once);

}  // namespace cubepack::cluster
