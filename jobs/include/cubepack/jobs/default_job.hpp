#pragma once
// The default job: examples/default.json, the job `make run` runs, as it was when cubepack was built. The
// server's page starts its form from it (GET /api/defaults), so a server needs no source tree to offer it.
#include <string_view>

#include "cubepack/jobs/job_config.hpp"

namespace cubepack {

/// The text of examples/default.json at build time.
[[nodiscard]] std::string_view defaultJobText();

/// defaultJobText() read, every default filled in: toJson of it is what `cubepack validate examples/default.json`
/// prints. Throws std::logic_error when the built-in text is not a valid job (a broken build).
[[nodiscard]] const JobConfig& defaultJob();

}  // namespace cubepack
