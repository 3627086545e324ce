#include "cubepack/jobs/default_job.hpp"

#include <stdexcept>

#include "default_job_text.hpp"

namespace cubepack {

std::string_view defaultJobText() { return generated::kDefaultJobText; }

const JobConfig& defaultJob() {
  static const JobConfig job = [] {
    JobParse parse = parseJobConfigText(defaultJobText());
    if (!parse.ok())
      throw std::logic_error("the built-in default job (examples/default.json) is invalid: " +
                             toString(parse.errors.front()));
    return std::move(parse.config);
  }();
  return job;
}

}  // namespace cubepack
