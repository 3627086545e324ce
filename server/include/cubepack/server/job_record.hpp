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

/// Where a job stands in a study: one of its shared pours, or one of its members.
struct StudyPart {
  std::string study_id;
  int member = -1;                   ///< the member's index in the study's order; -1 for a pour
  std::string name;                  ///< the member's name ("gamma=2_seed=1"), or the pour's ("seed=1")
  std::optional<std::string> after;  ///< for a member, the id of the pour job whose loose packing it starts from
  [[nodiscard]] bool isPour() const { return member < 0; }
};

/// What the server keeps of a study: its members are jobs (JobRecord::study names it).
struct StudyRecord {
  std::string id;                           ///< random UUID
  std::string name;                         ///< the study's "name"
  std::string study_json;                   ///< the filled-in study, JSON text (as study.json holds it)
  std::string created_at;                   ///< ISO 8601 UTC
  std::optional<std::string> cancelled_at;  ///< when a cancel was asked
};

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
  std::optional<StudyPart> study;          ///< when the job is part of a study
  std::optional<std::string> slurm_job;    ///< the Slurm job (or array task) running it, under --executor slurm
};

}  // namespace cubepack::server
