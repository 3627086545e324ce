#pragma once
// Where the queue's jobs run when they do not run on this machine's workers (the queue's own, the `local`
// executor): the queue hands an executor each job as it becomes ready (a study's ready pours or members
// together), and the executor keeps the job's status, progress and stream in the store and the hub until it
// ends, then tells the queue.
#include <chrono>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cubepack/server/job_record.hpp"

namespace cubepack::server {

/// The store's copy of a running job's progress is refreshed this often (and on each phase change), by the
/// queue's own workers and by every executor; the live copy in memory serves the API in between.
inline constexpr auto kProgressSaveInterval = std::chrono::seconds(1);

/// The executor cannot take jobs now (its cluster cannot be reached); the message says why.
class ExecutorUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Executor {
 public:
  virtual ~Executor() = default;
  /// Take up a job handed over before the server last stopped (it names its run, e.g. a Slurm job id).
  virtual void attach(const JobRecord& job) = 0;
  /// Start following the jobs; `ended(id)` is called after each job's last status change.
  virtual void start(std::function<void(const std::string& id)> ended) = 0;
  /// Run these jobs (one, or a study's ready jobs of one kind, to run as one group). Throws
  /// ExecutorUnavailable, in which case none was taken.
  virtual void submit(const std::vector<JobRecord>& jobs) = 0;
  /// Stop a job it runs; false when it is not one of its jobs.
  virtual bool cancel(const std::string& id) = 0;
  [[nodiscard]] virtual std::optional<JobProgress> liveProgress(const std::string& id) = 0;
  /// Jobs it has taken that have not ended.
  [[nodiscard]] virtual std::size_t running() = 0;
  /// Why it cannot take jobs now; none when it can.
  [[nodiscard]] virtual std::optional<std::string> unavailable() = 0;
  /// Stop following the jobs (they go on where they run, and are taken up again by attach).
  virtual void shutdown() = 0;
};

}  // namespace cubepack::server
