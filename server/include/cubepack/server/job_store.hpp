#pragma once
// The job records in SQLite (DATA/jobs.db), in write-ahead-log mode: every change is committed before the call
// returns, so a server killed at any moment finds each job as it last was. Safe to call from any thread.
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "cubepack/server/job_record.hpp"

struct sqlite3;

namespace cubepack::server {

class JobStore {
 public:
  /// Open (or create) the database; throws std::runtime_error naming the path and SQLite's reason.
  explicit JobStore(const std::filesystem::path& path);
  ~JobStore();
  JobStore(const JobStore&) = delete;
  JobStore& operator=(const JobStore&) = delete;

  void insert(const JobRecord& job);
  [[nodiscard]] std::optional<JobRecord> find(const std::string& id);
  /// Every job, newest first.
  [[nodiscard]] std::vector<JobRecord> all();
  /// The jobs with this status, in submission order.
  [[nodiscard]] std::vector<JobRecord> withStatus(JobStatus status);

  /// Status change; started_at is set on the first start, finished_at when `status` is a finished one.
  void setStatus(const std::string& id, JobStatus status, const std::optional<std::string>& error = std::nullopt);
  void setProgress(const std::string& id, const JobProgress& progress);

 private:
  void execute(const char* sql);

  sqlite3* db_ = nullptr;
  std::mutex mutex_;
};

}  // namespace cubepack::server
