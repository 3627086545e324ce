#pragma once
// How a study's members are run: which of them share a pour. Members whose jobs pour alike (equal pour
// documents, the time step resolved as the job resolves it) start from one loose packing, poured once by the
// job of the first of them. The CLI's study runner and the server both run a study by this plan.
#include <optional>
#include <string>
#include <vector>

#include "cubepack/jobs/study_config.hpp"

namespace cubepack {

/// One pour shared by the members with the same pour document.
struct StudyPour {
  std::string name;  ///< "seed=<seed>" when each seed has one pour (a study of the vibration alone), else the
                     ///< name of its first member
  int member = 0;    ///< index of the member whose job makes it
};

struct StudyPlan {
  std::vector<JobConfig> jobs;       ///< each member's job, in the study's order
  std::vector<StudyPour> pours;
  std::vector<int> pour_of_member;   ///< for each member, the index of its pour
};

/// The plan of `study`; `threads`, when given, replaces each member's OpenMP threads.
[[nodiscard]] StudyPlan planStudy(const StudyParse& study, std::optional<int> threads = std::nullopt);

}  // namespace cubepack
