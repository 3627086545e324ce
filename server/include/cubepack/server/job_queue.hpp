#pragma once
// The queue of submitted jobs and the workers that run them, in submission order, through the same job runner
// as `cubepack run`, each into DATA/jobs/<id>/. A running job is stopped within one time step, whatever its size
// (for a cancel, which removes its checkpoint, or when the server stops, in which case it checkpoints and stays
// queued for the next start). With an executor (executor.hpp) the queue runs no workers: it hands each job to
// the executor as it becomes ready, a study's ready pours or members together.
#include <atomic>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cubepack/server/executor.hpp"
#include "cubepack/server/job_record.hpp"
#include "cubepack/server/job_store.hpp"
#include "cubepack/server/progress_hub.hpp"
#include "cubepack/server/server_log.hpp"

namespace cubepack::server {

struct JobQueueSettings {
  std::filesystem::path jobs_dir;   ///< DATA/jobs
  int workers = 1;                  ///< jobs run at once (-)
  int cores = 1;                    ///< cores the jobs share: workers x a job's threads never exceeds it (-)
  std::size_t max_queued = 100;     ///< jobs waiting, beyond which a submission is refused (-)
  /// Called after each status change of a job (from the thread that made it, without the queue's lock).
  std::function<void(const std::string& id)> on_change;
  /// Where the jobs run instead of the workers (e.g. Slurm); none: the workers run them.
  Executor* executor = nullptr;
};

/// What the queue recovered from the store on start.
struct Recovery {
  std::vector<std::string> queued;   ///< still waiting
  std::vector<std::string> resumed;  ///< were running: go on from their checkpoint
  std::vector<std::string> restarted;  ///< were running before their first checkpoint: start again
  std::vector<std::string> attached;   ///< handed to the executor before: taken up again, not run twice
};

class JobQueue {
 public:
  JobQueue(JobStore& store, ProgressHub& hub, ServerLog& log, JobQueueSettings settings);
  ~JobQueue();
  JobQueue(const JobQueue&) = delete;
  JobQueue& operator=(const JobQueue&) = delete;

  /// Put back the jobs the store holds as queued or running (in submission order), then start the workers.
  Recovery start();

  enum class SubmitResult { Accepted, QueueFull, Unavailable };
  /// Store the job as queued and queue it, unless the queue is full (or the executor cannot be reached:
  /// unavailable() says why).
  SubmitResult submit(const JobRecord& job);
  /// Queue several jobs at once, all or none, after `store_them` has stored them (as queued) in one go. A job
  /// whose study part names an `after` job waits for that one to be done (and fails if it ends otherwise).
  SubmitResult submitAll(const std::vector<JobRecord>& jobs, const std::function<void()>& store_them);

  enum class CancelResult { Cancelled, Stopping, Finished, Unknown };
  /// A queued job is cancelled at once; a running one stops within a step, and its checkpoint is removed.
  CancelResult cancel(const std::string& id);

  enum class ResumeResult { Queued, Unknown, NotStopped, Done, QueueFull };
  /// Queue a failed or cancelled job again: it goes on from its checkpoint (or starts over without one).
  ResumeResult resume(const std::string& id);

  /// The latest progress of a running job (fresher than the store's copy).
  [[nodiscard]] std::optional<JobProgress> liveProgress(const std::string& id);

  /// Why the executor cannot take jobs now; none when it can (always, for the workers).
  [[nodiscard]] std::optional<std::string> unavailable();

  [[nodiscard]] std::size_t queued();
  [[nodiscard]] std::size_t running();
  [[nodiscard]] int workers() const { return settings_.workers; }
  /// Threads a job asking for `threads` (0: all cores) gets.
  [[nodiscard]] int threadsFor(int threads) const;

  /// Stop taking jobs; running jobs checkpoint and return to the queue; waits for the workers.
  void shutdown();

 private:
  struct Running {
    std::atomic<bool> cancel{false};
    JobProgress progress;
  };
  void work();
  /// The executor's hand-over: each ready job (a study's ready pours or members together) goes to it.
  void dispatch();
  /// The first ready job and, when it is a study's, the study's other ready jobs of its kind (the mutex held).
  std::vector<std::string> nextReadyGroup(std::vector<std::pair<std::string, std::string>>& blocked);
  void failBlocked(const std::string& id, const std::string& why);
  void runOne(const std::string& id);
  /// The first queued job that may start now (the mutex held); a job whose `after` job ended without being
  /// done is taken too, and `blocked_by` says how that one ended.
  std::optional<std::string> nextReady(std::optional<std::string>& blocked_by);
  void changed(const std::string& id);

  JobStore& store_;
  ProgressHub& hub_;
  ServerLog& log_;
  JobQueueSettings settings_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::string> queue_;
  std::map<std::string, std::string> after_;  ///< queued job -> the job it waits for
  std::map<std::string, std::shared_ptr<Running>> running_;
  std::atomic<bool> stopping_{false};
  std::vector<std::thread> threads_;
};

}  // namespace cubepack::server
