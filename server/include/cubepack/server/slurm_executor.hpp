#pragma once
// The `slurm` executor: each job is submitted with sbatch as a `cubepack run` of its job.json in its folder
// under the shared directory (a study's ready pours, or its ready members, as one job array). One squeue call
// per poll gives the state of all its jobs; a job's progress comes from its series.csv, its end from its exit
// record (task_outcome.hpp). The Slurm job id of each job is kept in the store, so a restarted server takes its
// jobs up again instead of submitting them twice.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "cubepack/cluster/batch_script.hpp"
#include "cubepack/cluster/slurm_client.hpp"
#include "cubepack/jobs/progress_tracker.hpp"
#include "cubepack/server/executor.hpp"
#include "cubepack/server/job_store.hpp"
#include "cubepack/server/progress_hub.hpp"
#include "cubepack/server/series_follower.hpp"
#include "cubepack/server/server_log.hpp"

namespace cubepack::server {

struct SlurmExecutorSettings {
  std::filesystem::path jobs_dir;     ///< SHARED/jobs: the jobs' folders, seen by the nodes too
  std::filesystem::path scripts_dir;  ///< SHARED/slurm: the batch scripts and Slurm's own output
  cluster::BatchSettings batch;
  std::chrono::milliseconds poll{std::chrono::seconds(5)};  ///< between squeue calls
  int array_at_once = 0;              ///< tasks of an array running at once (%K); 0: as many as Slurm will
};

class SlurmExecutor : public Executor {
 public:
  SlurmExecutor(JobStore& store, ProgressHub& hub, ServerLog& log, SlurmExecutorSettings settings);
  ~SlurmExecutor() override;

  void attach(const JobRecord& job) override;
  void start(std::function<void(const std::string& id)> ended) override;
  void submit(const std::vector<JobRecord>& jobs) override;
  bool cancel(const std::string& id) override;
  std::optional<JobProgress> liveProgress(const std::string& id) override;
  std::size_t running() override;
  std::optional<std::string> unavailable() override;
  void shutdown() override;

 private:
  struct Tracked {
    Tracked(std::string slurm, std::shared_ptr<ProgressChannel> ch, SeriesFollower follower, ProgressTracker t, bool is_pour)
        : slurm_id(std::move(slurm)), channel(std::move(ch)), series(std::move(follower)), tracker(t), pour(is_pour) {}
    std::string slurm_id;
    std::shared_ptr<ProgressChannel> channel;
    SeriesFollower series;
    ProgressTracker tracker;
    bool pour = false;
    bool cancel_asked = false;
    std::chrono::steady_clock::time_point last_saved{};
    std::optional<std::string> saved_phase;
  };
  void track(const JobRecord& job);
  void pollLoop();
  void pollOnce();
  /// Follow the job's series.csv into its stream and progress.
  void follow(const std::string& id, Tracked& job);
  void finish(const std::string& id, Tracked& job, JobStatus status, const std::optional<std::string>& error);
  /// Run the job's script again (requeue; or a new submission when Slurm has forgotten the job).
  void again(const std::string& id, Tracked& job, const std::string& why);
  std::string submitScript(const std::string& name, const std::vector<cluster::BatchTask>& tasks, int threads,
                           const std::vector<std::string>& arguments);

  JobStore& store_;
  ProgressHub& hub_;
  ServerLog& log_;
  SlurmExecutorSettings settings_;
  cluster::SlurmClient slurm_;
  std::function<void(const std::string&)> ended_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::map<std::string, std::unique_ptr<Tracked>> jobs_;
  std::optional<std::string> unreachable_;
  std::chrono::steady_clock::time_point last_contact_{};  ///< when Slurm was last asked (by the poller)
  bool stopping_ = false;
  std::atomic<long> scripts_{0};  ///< batch scripts written, for their names
  std::thread poller_;
};

}  // namespace cubepack::server
