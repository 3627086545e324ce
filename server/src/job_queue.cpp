#include "cubepack/server/job_queue.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "cubepack/jobs/packing_job_runner.hpp"
#include "cubepack/jobs/job_config.hpp"
#include "cubepack/server/progress_record_json.hpp"
#include "cubepack/jobs/progress_tracker.hpp"
#include "cubepack/jobs/result_files.hpp"

namespace cubepack::server {

namespace {

using Clock = std::chrono::steady_clock;
// The store's copy of a running job's progress is refreshed this often (and on each phase change); the
// live copy in memory serves the API in between.
constexpr auto kProgressSaveInterval = std::chrono::seconds(1);

}  // namespace

JobQueue::JobQueue(JobStore& store, ProgressHub& hub, ServerLog& log, JobQueueSettings settings)
    : store_(store), hub_(hub), log_(log), settings_(std::move(settings)) {
  settings_.workers = std::max(1, settings_.workers);
  settings_.cores = std::max(1, settings_.cores);
}

JobQueue::~JobQueue() { shutdown(); }

int JobQueue::threadsFor(int threads) const {
  const int share = std::max(1, settings_.cores / settings_.workers);
  return threads <= 0 ? share : std::min(threads, share);
}

Recovery JobQueue::start() {
  Recovery recovery;
  std::vector<JobRecord> pending = store_.withStatus(JobStatus::Running);
  for (const JobRecord& job : pending) {
    // Interrupted jobs go first: they were started before any job still waiting.
    if (std::filesystem::exists(settings_.jobs_dir / job.id / result_file::kCheckpoint)) recovery.resumed.push_back(job.id);
    else recovery.restarted.push_back(job.id);
  }
  for (const JobRecord& job : store_.withStatus(JobStatus::Queued)) {
    pending.push_back(job);
    recovery.queued.push_back(job.id);
  }
  {
    std::lock_guard lock(mutex_);
    for (const JobRecord& job : pending) {
      hub_.open(job.id);
      queue_.push_back(job.id);
    }
  }
  for (int i = 0; i < settings_.workers; ++i) threads_.emplace_back([this] { work(); });
  return recovery;
}

JobQueue::SubmitResult JobQueue::submit(const JobRecord& job) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ || queue_.size() >= settings_.max_queued) return SubmitResult::QueueFull;
    hub_.open(job.id);
    store_.insert(job);
    queue_.push_back(job.id);
  }
  log_.write("job", {{"id", job.id}, {"name", job.name}, {"status", "queued"}});
  wake_.notify_one();
  return SubmitResult::Accepted;
}

JobQueue::CancelResult JobQueue::cancel(const std::string& id) {
  {
    std::lock_guard lock(mutex_);
    if (const auto it = running_.find(id); it != running_.end()) {
      it->second->cancel = true;
      return CancelResult::Stopping;
    }
    const auto it = std::find(queue_.begin(), queue_.end(), id);
    if (it != queue_.end()) {
      queue_.erase(it);
      store_.setStatus(id, JobStatus::Cancelled);
    } else {
      const auto job = store_.find(id);
      if (!job) return CancelResult::Unknown;
      if (isFinished(job->status)) return CancelResult::Finished;
      store_.setStatus(id, JobStatus::Cancelled);  // queued in the store but not here: a stopping server
    }
  }
  hub_.close(id, "cancelled");
  log_.write("job", {{"id", id}, {"status", "cancelled"}});
  return CancelResult::Cancelled;
}

std::optional<JobProgress> JobQueue::liveProgress(const std::string& id) {
  std::lock_guard lock(mutex_);
  const auto it = running_.find(id);
  if (it == running_.end()) return std::nullopt;
  return it->second->progress;
}

std::size_t JobQueue::queued() {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

std::size_t JobQueue::running() {
  std::lock_guard lock(mutex_);
  return running_.size();
}

void JobQueue::shutdown() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
}

void JobQueue::work() {
  for (;;) {
    std::string id;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      id = queue_.front();
      queue_.pop_front();
      running_[id] = std::make_shared<Running>();
    }
    runOne(id);
    std::lock_guard lock(mutex_);
    running_.erase(id);
  }
}

void JobQueue::runOne(const std::string& id) {
  std::shared_ptr<Running> state;
  {
    std::lock_guard lock(mutex_);
    state = running_.at(id);
  }
  auto fail = [&](const std::string& message) {
    store_.setStatus(id, JobStatus::Failed, message);
    hub_.close(id, "failed");
    log_.write("job", {{"id", id}, {"status", "failed"}, {"error", message}});
  };
  try {
    const auto record = store_.find(id);
    if (!record) return;
    JobParse parse = parseJobConfig(nlohmann::json::parse(record->job_json));
    if (!parse.ok()) return fail("the stored job no longer reads: " + toString(parse.errors.front()));
    JobConfig config = std::move(parse.config);
    config.simulation().threads = threadsFor(config.simulation().threads);
    const auto folder = settings_.jobs_dir / id;
    const bool resume = std::filesystem::exists(folder / result_file::kCheckpoint);

    store_.setStatus(id, JobStatus::Running);
    log_.write("job", {{"id", id}, {"status", "running"}, {"resume", resume}, {"threads", config.simulation().threads}});
    const auto channel = hub_.open(id);
    ProgressTracker tracker(config.packing().job);
    long seq = 0;
    auto last_saved = Clock::now() - kProgressSaveInterval;
    std::optional<std::string> saved_phase;

    PackingRunOptions run;
    run.out = folder;
    run.resume = resume;
    run.on_progress = [&](const ProgressRecord& r, bool) {
      tracker.add(r);
      channel->publish(seq, progressRecordJson(r, seq).dump());
      ++seq;
      const JobProgress& p = tracker.progress();
      {
        std::lock_guard lock(mutex_);
        state->progress = p;
      }
      if (p.phase != saved_phase || Clock::now() - last_saved >= kProgressSaveInterval) {
        store_.setProgress(id, p);
        saved_phase = p.phase;
        last_saved = Clock::now();
      }
    };
    run.stop_requested = [&] { return stopping_.load(); };
    run.cancel_requested = [&] { return state->cancel.load(); };

    const PackingRunOutcome outcome = runPackingJob(config, run);
    JobProgress final_progress = tracker.progress();
    if (outcome.finished) {
      final_progress.fraction = 1;
      const double loose = outcome.result->loose.density.solid;
      if (std::isfinite(loose)) final_progress.loose_density = loose;
      store_.setProgress(id, final_progress);
      store_.setStatus(id, JobStatus::Done);
      hub_.close(id, "done");
      log_.write("job", {{"id", id}, {"status", "done"}, {"records", seq}});
    } else if (state->cancel) {
      store_.setProgress(id, final_progress);
      store_.setStatus(id, JobStatus::Cancelled);
      hub_.close(id, "cancelled");
      log_.write("job", {{"id", id}, {"status", "cancelled"}});
    } else {
      // The server is stopping: the job checkpointed and goes on at the next start.
      store_.setProgress(id, final_progress);
      store_.setStatus(id, JobStatus::Queued);
      hub_.close(id, std::nullopt);
      log_.write("job", {{"id", id}, {"status", "queued"}, {"checkpointed", true}});
    }
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

}  // namespace cubepack::server
