#include "cubepack/server/job_record.hpp"

namespace cubepack::server {

const char* statusName(JobStatus status) {
  switch (status) {
    case JobStatus::Queued: return "queued";
    case JobStatus::Running: return "running";
    case JobStatus::Done: return "done";
    case JobStatus::Failed: return "failed";
    case JobStatus::Cancelled: return "cancelled";
  }
  return "queued";
}

std::optional<JobStatus> parseStatus(std::string_view name) {
  for (JobStatus s : {JobStatus::Queued, JobStatus::Running, JobStatus::Done, JobStatus::Failed, JobStatus::Cancelled})
    if (name == statusName(s)) return s;
  return std::nullopt;
}

}  // namespace cubepack::server
