#pragma once
// What the server keeps of one job: its identity, the job itself, where it stands and its latest progress.
#include <optional>
#include <string>
#include <string_view>

#include "cubepack/jobs/progress_tracker.hpp"

namespace cubepack::server {

enum class JobStatus { Queued, Running, Done, Failed, Cancelled };

[[nodiscard]] const char* statusName(JobStatus status);
/// The status named `name`; nullopt for an unknown name.
[[nodiscard]] std::optional<JobStatus> parseStatus(std::string_view name);
/// Done, failed or cancelled: the job will not run again.
[[nodiscard]] inline bool isFinished(JobStatus s) {
  return s == JobStatus::Done || s == JobStatus::Failed || s == JobStatus::Cancelled;
}

struct JobRecord {
  std::string id;                          ///< random UUID
  std::string name;                        ///< the job's "name"
  std::string job_json;                    ///< the filled-in job, JSON text
  JobStatus status = JobStatus::Queued;
  std::string created_at;                  ///< ISO 8601 UTC
  std::optional<std::string> started_at;   ///< first start
  std::optional<std::string> finished_at;
  std::optional<std::string> error;        ///< why it failed
  JobProgress progress;
};

}  // namespace cubepack::server
