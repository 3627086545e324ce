#pragma once
// The pictures of a study: final and loose density against each varied parameter with the seed scatter as
// error bars (for two axes, one curve per value of the other), and the structure against density over all
// members (CN, P4 and the face-face fraction against the final density, the RLP and RCP marked), the chart the
// random packings are read from.
#include <filesystem>
#include <string>
#include <vector>

#include "cubepack/jobs/study_results.hpp"

namespace cubepack {

/// Write the pictures into `folder`; returns the file names written.
std::vector<std::string> writeStudyPictures(const std::filesystem::path& folder, const StudyParse& study,
                                            const std::vector<MemberRow>& rows, const StudySummary& summary);

}  // namespace cubepack
