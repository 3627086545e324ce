#pragma once
// Runs a study: its pours first (one per seed and pour, shared by the members that differ only in their
// vibration or relaxation), then its members, K at a time, each through the job runner into its own folder;
// then the study's tables and pictures. Rerun on the same folder, it skips what has finished and resumes what
// was stopped from its checkpoint.
//
//   OUT/study.json      the study with its defaults filled in
//   OUT/members.csv     one row per member (study_results.hpp), rewritten as members finish
//   OUT/summary.csv, OUT/summary.json   grouped over seeds, with the RLP and RCP estimates
//   OUT/density_vs_<axis>.png, OUT/cn_vs_density.png, OUT/p4_vs_density.png, OUT/face_face_vs_density.png
//   OUT/pours/<pour>/   the shared pours (loose.h5 holds the state the members go on from)
//   OUT/members/<member>/   each member's job folder, as `cubepack run` writes it
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "cubepack/jobs/study_config.hpp"
#include "cubepack/jobs/study_results.hpp"

namespace cubepack {

struct StudyProgress {
  int members = 0, done = 0, running = 0, queued = 0, failed = 0;
  int pours = 0, pours_done = 0, pours_running = 0;
  double elapsed = 0;   ///< wall time of this run (s)
  double eta = -1;      ///< estimated wall time left (s); < 0 while unknown
};

struct StudyRunOptions {
  std::filesystem::path out;
  int parallel = 0;     ///< jobs at once; 0: one per core
  int threads = 1;      ///< OpenMP threads of each job
  /// Called (from any worker, one call at a time) when a member or pour starts or ends.
  std::function<void(const StudyProgress&)> on_progress;
  /// Called (likewise) with a member's row whenever its status changes.
  std::function<void(const MemberRow&)> on_member;
  /// Asked between progress records of every running job: when true, they checkpoint and the study returns.
  std::function<bool()> stop_requested;
};

struct StudyRunOutcome {
  bool finished = false;             ///< every member done or failed; false: stopped, resumable
  std::vector<MemberRow> rows;       ///< in the study's order
  StudySummary summary;
};

/// Make OUT/members/, OUT/pours/ and OUT/study.json (the study filled in); throws std::runtime_error when OUT
/// holds another study (its study.json differs) or a file cannot be written.
void prepareStudyFolder(const StudyParse& study, const std::filesystem::path& out);

/// Throws std::runtime_error when OUT holds another study (its study.json differs) or a file cannot be written.
StudyRunOutcome runStudy(const StudyParse& study, const StudyRunOptions& options);

/// The PackingResult of a member that finished in `folder` earlier, measured again from its result.h5 and
/// loose.h5 (the same numbers the run found: the analysis is deterministic).
[[nodiscard]] PackingResult readFinishedJob(const std::filesystem::path& folder, const JobConfig& job);

}  // namespace cubepack
