#pragma once
// The job records in SQLite (DATA/jobs.db), in write-ahead-log mode: every change is committed before the call
// returns, so a server killed at any moment finds each job as it last was. Studies are kept beside the jobs:
// a study's record, its progress records, and its pours and members as jobs that name it. Safe to call from any thread.
//
// When the disk is full, SQLite rolls the change back (the database stays as it was) and a new job cannot be
// inserted (StoreFull). A status or progress change is kept in memory instead, shown by every read, and
// written at the next write or retryPending() that finds room: the running server tells the truth, and a
// server killed meanwhile finds the job as it last was written (a running job then goes on from its checkpoint).
#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>
#include <optional>
#include <string>
#include <vector>

#include "cubepack/server/job_record.hpp"

struct sqlite3;

namespace cubepack::server {

/// The database could not be written: no space left on its device.
class StoreFull : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class JobStore {
 public:
  /// Open (or create) the database; throws std::runtime_error naming the path and SQLite's reason.
  explicit JobStore(const std::filesystem::path& path);
  ~JobStore();
  JobStore(const JobStore&) = delete;
  JobStore& operator=(const JobStore&) = delete;

  /// Throws StoreFull when the disk is full.
  void insert(const JobRecord& job);
  [[nodiscard]] std::optional<JobRecord> find(const std::string& id);
  /// Every job, newest first.
  [[nodiscard]] std::vector<JobRecord> all();
  /// The jobs with this status, in submission order.
  [[nodiscard]] std::vector<JobRecord> withStatus(JobStatus status);

  /// Status change; started_at is set on the first start, finished_at when `status` is a finished one (and
  /// cleared when the job is queued again). Kept in memory when the disk is full.
  void setStatus(const std::string& id, JobStatus status, const std::optional<std::string>& error = std::nullopt);
  void setProgress(const std::string& id, const JobProgress& progress);
  /// The Slurm job (or array task, "123_4") the job was handed to; none: not (or no longer) Slurm's. Throws
  /// StoreFull when the disk is full (the job is then not handed over).
  void setSlurmJob(const std::string& id, const std::optional<std::string>& slurm_job);

  /// A study and its jobs (pours and members), all or nothing. Throws StoreFull when the disk is full.
  void insertStudy(const StudyRecord& study, const std::vector<JobRecord>& jobs);
  [[nodiscard]] std::optional<StudyRecord> findStudy(const std::string& id);
  /// Every study, newest first.
  [[nodiscard]] std::vector<StudyRecord> allStudies();
  /// A study's jobs in submission order (its pours, then its members).
  [[nodiscard]] std::vector<JobRecord> jobsOfStudy(const std::string& study_id);
  /// Record that the study was cancelled (the first time only).
  void setStudyCancelled(const std::string& id);
  /// Record `seq` of a study's progress stream (kept once: a record already stored is left as it is).
  void appendStudyEvent(const std::string& study_id, long seq, const std::string& record);
  /// A study's progress records in order.
  [[nodiscard]] std::vector<std::string> studyEvents(const std::string& study_id);

  /// Write the changes kept in memory, if there is room now; returns how many are still waiting.
  std::size_t retryPending();
  /// Changes kept in memory because the disk was full.
  [[nodiscard]] std::size_t pending();

 private:
  struct StatusChange {
    JobStatus status;
    std::optional<std::string> error;
    std::string at;  ///< when it happened (ISO 8601 UTC)
  };
  struct Pending {
    std::optional<StatusChange> status;
    std::optional<JobProgress> progress;
  };
  void execute(const char* sql);
  void addMissingColumns();
  void insertRow(const JobRecord& job);  ///< the mutex held
  void writeStatus(const std::string& id, const StatusChange& change);
  void writeProgress(const std::string& id, const JobProgress& progress);
  /// Write what is pending, oldest first, until the disk is full again (the mutex held).
  void flushPending();
  /// The record as the server knows it: the stored row with the pending changes on top.
  void overlay(JobRecord& record) const;

  sqlite3* db_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, Pending> pending_;
};

}  // namespace cubepack::server
