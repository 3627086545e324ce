#pragma once
// `cubepack study`: run a study (a parameter sweep with seeds) on this machine, resumably, or submit it to Slurm.
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>

#include "cubepack/cli/progress_meter.hpp"
#include "cubepack/cluster/batch_script.hpp"
#include "cubepack/jobs/study_config.hpp"

namespace cubepack {

struct StudyCommandOptions {
  std::filesystem::path study;                 ///< the study file; with `resume`, OUT/study.json
  std::optional<std::filesystem::path> out;    ///< default runs/<study name>/
  bool resume = false;                         ///< continue the study in `out`
  int parallel = 0;                            ///< jobs at once; 0: one per core
  int threads = 1;                             ///< OpenMP threads per job
  int max_members = StudyLimits{}.max_members;  ///< members the study may have
  ProgressMeter::Style progress = ProgressMeter::Style::Silent;
  bool slurm = false;                          ///< submit it to Slurm (slurm_study.hpp) instead of running it here
  std::function<bool()> stop_requested;        ///< when true, the running members checkpoint and the study returns
  cluster::BatchSettings slurm_batch;          ///< with `slurm`: partition, #SBATCH options, set-up, cubepack's path
};

/// Messages and the closing table on `out`, errors (`field: message`) on `err`, progress on `progress_out`.
int studyCommand(const StudyCommandOptions& options, std::ostream& out, std::ostream& err,
                 std::FILE* progress_out = stderr);

}  // namespace cubepack
