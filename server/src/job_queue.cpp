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
// How often an idle worker tries to write the store's changes that waited for disk space.
constexpr auto kStoreRetryInterval = std::chrono::seconds(2);
// A failure while the data folder has less than this free is taken for a full disk.
constexpr std::uintmax_t kLowSpace = 256 * 1024;

/// The name of the file in `folder` that `error` names ("checkpoint.h5" for ".../<id>/checkpoint.h5.tmp").
std::string fileNamed(const std::string& error, const std::filesystem::path& folder) {
  const std::string prefix = folder.string() + "/";
  const auto at = error.find(prefix);
  if (at == std::string::npos) return "";
  std::string name;
  for (std::size_t i = at + prefix.size(); i < error.size(); ++i) {
    const char c = error[i];
    if (c == ':' || c == ' ' || c == ')' || c == '\'' || c == '"' || c == '/') break;
    name += c;
  }
  constexpr std::string_view kAside = ".tmp";
  if (name.size() > kAside.size() && name.ends_with(kAside)) name.resize(name.size() - kAside.size());
  return name;
}

/// For a job that failed because its data folder is full: a message that says so, which file it was
/// writing, and how to go on; nullopt for any other failure.
std::optional<std::string> diskFullMessage(const std::string& error, const std::filesystem::path& folder,
                                           const std::string& id) {
  std::error_code ec;
  const auto space = std::filesystem::space(folder.parent_path(), ec);
  const bool says_so = error.find("No space left on device") != std::string::npos ||
                       error.find("disk is full") != std::string::npos ||
                       error.find("errno = 28") != std::string::npos;
  if (!says_so && (ec || space.available >= kLowSpace)) return std::nullopt;
  const std::string file = fileNamed(error, folder);
  return "no space left on device writing " + (file.empty() ? std::string("the job's files") : file) + " (" +
         std::to_string(ec ? 0 : space.available / 1024) + " KiB free in " + folder.parent_path().parent_path().string() +
         "); the job's last checkpoint is kept: free some space, then resume it with POST /api/jobs/" + id +
         "/resume. (" + error + ")";
}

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
  if (settings_.executor) {
    // Jobs the executor took before the server stopped run there still: take them up, never run them twice.
    std::vector<JobRecord> waiting;
    for (JobRecord& job : pending) {
      if (!job.slurm_job) {
        waiting.push_back(std::move(job));
        continue;
      }
      settings_.executor->attach(job);
      recovery.attached.push_back(job.id);
      for (auto* list : {&recovery.queued, &recovery.resumed, &recovery.restarted})
        list->erase(std::remove(list->begin(), list->end(), job.id), list->end());
    }
    pending = std::move(waiting);
  }
  {
    std::lock_guard lock(mutex_);
    for (const JobRecord& job : pending) {
      hub_.open(job.id);
      queue_.push_back(job.id);
      if (job.study && job.study->after) after_[job.id] = *job.study->after;
    }
  }
  if (settings_.executor) {
    settings_.executor->start([this](const std::string& id) {
      changed(id);
      wake_.notify_all();  // the end of a job may free one that waits for it
    });
    threads_.emplace_back([this] { dispatch(); });
  } else {
    for (int i = 0; i < settings_.workers; ++i) threads_.emplace_back([this] { work(); });
  }
  return recovery;
}

std::optional<std::string> JobQueue::unavailable() {
  return settings_.executor ? settings_.executor->unavailable() : std::nullopt;
}

JobQueue::SubmitResult JobQueue::submit(const JobRecord& job) {
  if (unavailable()) return SubmitResult::Unavailable;
  {
    std::lock_guard lock(mutex_);
    if (stopping_ || queue_.size() >= settings_.max_queued) return SubmitResult::QueueFull;
    store_.insert(job);  // throws StoreFull when the disk is full: nothing else has changed
    hub_.open(job.id);
    queue_.push_back(job.id);
  }
  log_.write("job", {{"id", job.id}, {"name", job.name}, {"status", "queued"}});
  wake_.notify_one();
  return SubmitResult::Accepted;
}

JobQueue::SubmitResult JobQueue::submitAll(const std::vector<JobRecord>& jobs, const std::function<void()>& store_them) {
  if (unavailable()) return SubmitResult::Unavailable;
  {
    std::lock_guard lock(mutex_);
    if (stopping_ || queue_.size() + jobs.size() > settings_.max_queued) return SubmitResult::QueueFull;
    store_them();  // throws StoreFull when the disk is full: nothing else has changed
    for (const JobRecord& job : jobs) {
      hub_.open(job.id);
      queue_.push_back(job.id);
      if (job.study && job.study->after) after_[job.id] = *job.study->after;
    }
  }
  for (const JobRecord& job : jobs) log_.write("job", {{"id", job.id}, {"name", job.name}, {"status", "queued"}});
  wake_.notify_all();
  return SubmitResult::Accepted;
}

void JobQueue::changed(const std::string& id) {
  if (settings_.on_change) settings_.on_change(id);
}

std::optional<std::string> JobQueue::nextReady(std::optional<std::string>& blocked_by) {
  for (auto it = queue_.begin(); it != queue_.end(); ++it) {
    const auto after = after_.find(*it);
    if (after != after_.end()) {
      const auto before = store_.find(after->second);
      const bool waiting = before && !isFinished(before->status);
      if (waiting) continue;
      if (!before || before->status != JobStatus::Done)
        blocked_by = "the job it starts from (" + after->second + ") " +
                     (before ? std::string("ended ") + statusName(before->status) : std::string("is unknown"));
    }
    std::string id = *it;
    queue_.erase(it);
    after_.erase(id);
    return id;
  }
  return std::nullopt;
}

JobQueue::CancelResult JobQueue::cancel(const std::string& id) {
  if (settings_.executor && settings_.executor->cancel(id)) return CancelResult::Stopping;
  {
    std::lock_guard lock(mutex_);
    if (const auto it = running_.find(id); it != running_.end()) {
      it->second->cancel = true;
      return CancelResult::Stopping;
    }
    const auto it = std::find(queue_.begin(), queue_.end(), id);
    if (it != queue_.end()) {
      queue_.erase(it);
      after_.erase(id);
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
  changed(id);
  return CancelResult::Cancelled;
}

JobQueue::ResumeResult JobQueue::resume(const std::string& id) {
  {
    std::lock_guard lock(mutex_);
    if (running_.count(id) || std::find(queue_.begin(), queue_.end(), id) != queue_.end())
      return ResumeResult::NotStopped;
    const auto job = store_.find(id);
    if (!job) return ResumeResult::Unknown;
    if (job->status == JobStatus::Done) return ResumeResult::Done;
    if (!isFinished(job->status)) return ResumeResult::NotStopped;
    if (stopping_ || queue_.size() >= settings_.max_queued) return ResumeResult::QueueFull;
    if (job->slurm_job) store_.setSlurmJob(id, std::nullopt);  // handed over again when it is its turn
    store_.setStatus(id, JobStatus::Queued);
    hub_.open(id);
    queue_.push_back(id);
    if (job->study && job->study->after) after_[id] = *job->study->after;
  }
  log_.write("job", {{"id", id}, {"status", "queued"}, {"resumed_by", "api"}});
  changed(id);
  wake_.notify_all();
  return ResumeResult::Queued;
}

std::optional<JobProgress> JobQueue::liveProgress(const std::string& id) {
  if (settings_.executor) return settings_.executor->liveProgress(id);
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
  if (settings_.executor) return settings_.executor->running();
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
  if (settings_.executor) settings_.executor->shutdown();
}

void JobQueue::work() {
  for (;;) {
    std::string id;
    std::optional<std::string> blocked_by;
    {
      std::unique_lock lock(mutex_);
      std::optional<std::string> next;
      while (!stopping_ && !(next = nextReady(blocked_by))) {
        // Woken by a submission or by the end of a job (which may free one that waits for it).
        if (wake_.wait_for(lock, kStoreRetryInterval) == std::cv_status::timeout && store_.pending() > 0) {
          lock.unlock();
          store_.retryPending();
          lock.lock();
        }
      }
      if (stopping_) {
        if (next) queue_.push_front(*next);
        return;
      }
      id = *next;
      running_[id] = std::make_shared<Running>();
    }
    if (blocked_by) {
      failBlocked(id, *blocked_by);
    } else {
      try {
        runOne(id);
      } catch (const std::exception& e) {
        // A worker never ends with an error: the job is failed and the next one runs.
        log_.write("error", {{"id", id}, {"error", e.what()}});
      }
    }
    {
      std::lock_guard lock(mutex_);
      running_.erase(id);
    }
    changed(id);
    wake_.notify_all();
  }
}

void JobQueue::failBlocked(const std::string& id, const std::string& why) {
  store_.setStatus(id, JobStatus::Failed, why);
  hub_.close(id, "failed");
  log_.write("job", {{"id", id}, {"status", "failed"}, {"error", why}});
}

std::vector<std::string> JobQueue::nextReadyGroup(std::vector<std::pair<std::string, std::string>>& blocked) {
  std::vector<std::string> group;
  std::optional<std::string> blocked_by;
  const auto first = nextReady(blocked_by);
  if (!first) return group;
  if (blocked_by) {
    blocked.emplace_back(*first, *blocked_by);
    return group;
  }
  group.push_back(*first);
  const auto record = store_.find(*first);
  if (!record || !record->study) return group;
  const StudyPart& part = *record->study;
  for (auto it = queue_.begin(); it != queue_.end();) {
    const auto other = store_.find(*it);
    bool ready = other && other->study && other->study->study_id == part.study_id &&
                 other->study->isPour() == part.isPour();
    if (ready && other->study->after) {
      const auto before = store_.find(*other->study->after);
      ready = before && before->status == JobStatus::Done;
    }
    if (!ready) {
      ++it;
      continue;
    }
    group.push_back(*it);
    after_.erase(*it);
    it = queue_.erase(it);
  }
  return group;
}

void JobQueue::dispatch() {
  for (;;) {
    std::vector<std::string> group;
    std::vector<std::pair<std::string, std::string>> blocked;
    {
      std::unique_lock lock(mutex_);
      while (!stopping_ && (group = nextReadyGroup(blocked)).empty() && blocked.empty()) {
        if (wake_.wait_for(lock, kStoreRetryInterval) == std::cv_status::timeout && store_.pending() > 0) {
          lock.unlock();
          store_.retryPending();
          lock.lock();
        }
      }
      if (stopping_) {
        for (auto it = group.rbegin(); it != group.rend(); ++it) queue_.push_front(*it);
        return;
      }
    }
    for (const auto& [id, why] : blocked) {
      failBlocked(id, why);
      changed(id);
    }
    if (group.empty()) continue;
    std::vector<JobRecord> records;
    for (const auto& id : group)
      if (auto record = store_.find(id)) records.push_back(std::move(*record));
    try {
      settings_.executor->submit(records);
    } catch (const std::exception& e) {
      // Slurm cannot be reached (or the store is full): the jobs stay queued, first in line, and are handed
      // over again shortly.
      log_.write("error", {{"jobs", group}, {"error", std::string("cannot hand the jobs over: ") + e.what()}});
      std::unique_lock lock(mutex_);
      for (auto it = records.rbegin(); it != records.rend(); ++it) {
        queue_.push_front(it->id);
        if (it->study && it->study->after) after_[it->id] = *it->study->after;
      }
      wake_.wait_for(lock, kStoreRetryInterval, [&] { return stopping_.load(); });
    }
  }
}

void JobQueue::runOne(const std::string& id) {
  std::shared_ptr<Running> state;
  {
    std::lock_guard lock(mutex_);
    state = running_.at(id);
  }
  auto fail = [&](const std::string& error) {
    const auto full = diskFullMessage(error, settings_.jobs_dir / id, id);
    const std::string message = full.value_or(error);
    store_.setStatus(id, JobStatus::Failed, message);
    hub_.close(id, "failed");
    log_.write("job", {{"id", id}, {"status", "failed"}, {"disk_full", full.has_value()}, {"error", message}});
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
    changed(id);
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
    // A study's pour stops at its loose packing; its members go on from there.
    const auto& part = record->study;
    run.pour_only = part && part->isPour();
    if (part && part->after && !resume) run.pour_from = settings_.jobs_dir / *part->after / result_file::kLoose;
    run.stop_requested = [&] { return stopping_.load(); };
    run.cancel_requested = [&] { return state->cancel.load(); };

    const PackingRunOutcome outcome = runPackingJob(config, run);
    JobProgress final_progress = tracker.progress();
    if (outcome.finished || outcome.poured) {
      final_progress.fraction = 1;
      if (outcome.result) {
        const double loose = outcome.result->loose.density.solid;
        if (std::isfinite(loose)) final_progress.loose_density = loose;
      } else if (final_progress.density) {
        final_progress.loose_density = final_progress.density;  // a pour ends at its loose packing
      }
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
