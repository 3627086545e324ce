#pragma once
// Studies on the server. A study is stored with its jobs: one per shared pour and one per member, as the CLI's
// study runner plans them (study_plan.hpp). They go through the job queue like any job (so they survive a
// killed server the same way), a member waiting for its pour. As they change, the service keeps the study's
// tables in DATA/studies/<id>/ (members.csv, summary.csv, summary.json; the pictures once every member has
// ended) and its progress stream: a record per pour or member state change, a member's result with its
// "done" record, and a last record when the study ends.
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cubepack/jobs/study_config.hpp"
#include "cubepack/jobs/study_results.hpp"
#include "cubepack/server/job_queue.hpp"
#include "cubepack/server/job_store.hpp"
#include "cubepack/server/progress_hub.hpp"
#include "cubepack/server/server_log.hpp"

namespace cubepack::server {

struct StudyServiceSettings {
  std::filesystem::path studies_dir;  ///< DATA/studies
  std::filesystem::path jobs_dir;     ///< DATA/jobs
};

class StudyService {
 public:
  StudyService(JobStore& store, JobQueue& queue, ProgressHub& hub, ServerLog& log, StudyServiceSettings settings);

  /// Take up the studies that had not ended when the server last stopped (their tables and streams), and end
  /// those whose last member ended meanwhile. Call before the queue starts.
  void start();

  struct Submitted {
    std::optional<StudyRecord> study;  ///< when accepted
    std::vector<ConfigError> errors;   ///< why not, each with its field path in the study
    bool queue_full = false;           ///< valid, but the queue has no room for its jobs
    std::optional<std::string> unavailable;  ///< valid, but the executor cannot take jobs now: why
  };
  /// Check the study (as `cubepack study` does, with these limits), then store and queue its jobs.
  /// Throws StoreFull when the disk is full (nothing is stored).
  Submitted submit(std::string_view body, const StudyLimits& limits);

  enum class CancelResult { Cancelled, Finished, Unknown };
  /// Cancel every job of the study that has not ended (members first, then pours).
  CancelResult cancel(const std::string& id);

  /// The queue's news of a job's status change.
  void jobChanged(const std::string& job_id);

  /// The study as the API shows it; nullopt for an unknown id.
  [[nodiscard]] std::optional<nlohmann::json> studyJson(const std::string& id);
  /// Every study, newest first, as studyJson has them.
  [[nodiscard]] nlohmann::json listJson();

  /// The study's progress channel while it has not ended, else null (its records are all stored).
  [[nodiscard]] std::shared_ptr<ProgressChannel> channel(const std::string& id);
  /// The stored progress records of a study, parsed.
  [[nodiscard]] std::vector<nlohmann::json> records(const std::string& id);
  /// How the study ended ("done", "failed", "cancelled"), or nullopt while it runs.
  [[nodiscard]] std::optional<std::string> endStatus(const std::string& id);

  /// The study's folder, DATA/studies/<id>.
  [[nodiscard]] std::filesystem::path folder(const std::string& id) const { return settings_.studies_dir / id; }
  /// True for the names of a study's files that the API serves (study.json, the tables, the pictures).
  [[nodiscard]] static bool isStudyFileName(std::string_view name);
  /// The study's files that exist: [{"name", "size", "url"}, ...].
  [[nodiscard]] nlohmann::json filesJson(const std::string& id) const;

 private:
  /// What is kept in memory of a study that has not ended.
  struct Live {
    StudyRecord record;
    StudyParse parse;
    std::vector<MemberRow> rows;
    std::vector<std::string> pour_names;  ///< of each member's pour
    std::shared_ptr<ProgressChannel> channel;
    long next_seq = 0;
    std::map<std::string, std::string> published;  ///< job id -> the status its last record gave
  };
  /// The live state of study `id`, read back from the store and the job folders when missing (the lock held).
  Live* live(const std::string& id);
  void update(Live& study, const JobRecord& job);
  /// A record for each job of the study whose status has changed since its last record (in the store's order,
  /// so that the stream tells each change once, whichever job's news comes first).
  /// Returns the study's jobs as it found them.
  std::vector<JobRecord> catchUp(Live& study);
  void publish(Live& study, nlohmann::json record);
  void writeTables(const Live& study);
  /// When every job of the study has ended (`jobs` as catchUp found them): the pictures, the last record, and
  /// the live state dropped.
  void finishIfEnded(Live& study, const std::vector<JobRecord>& jobs);

  JobStore& store_;
  JobQueue& queue_;
  ProgressHub& hub_;
  ServerLog& log_;
  StudyServiceSettings settings_;
  std::mutex mutex_;
  std::map<std::string, std::unique_ptr<Live>> live_;
};

}  // namespace cubepack::server
