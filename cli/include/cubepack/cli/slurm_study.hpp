#pragma once
// `cubepack study STUDY.json --executor slurm`: the study's folder made as `cubepack study` makes it, then three
// submissions: its pours as one job array, its members as another that starts once the pours have ended
// (--dependency=afterany; a member whose pour failed fails on its missing loose.h5), and a last job after the
// members that writes the study's tables and pictures (`cubepack study --resume` of the folder, which finds
// every member's result there). Returns at once; squeue shows the jobs.
#include <filesystem>
#include <iosfwd>

#include "cubepack/cluster/batch_script.hpp"
#include "cubepack/jobs/study_config.hpp"

namespace cubepack {

struct SlurmStudyOptions {
  std::filesystem::path out;        ///< the study's folder, seen by the nodes too
  int parallel = 0;                 ///< tasks of each array at once (%K); 0: as many as Slurm will
  int threads = 1;                  ///< CPUs of each task
  cluster::BatchSettings batch;
};

/// Messages on `out`, errors on `err`; the exit code (1 when Slurm refuses or cannot be reached).
int submitStudyToSlurm(const StudyParse& study, const SlurmStudyOptions& options, std::ostream& out, std::ostream& err);

}  // namespace cubepack
