#include "cubepack/server/slurm_executor.hpp"

#include <algorithm>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cubepack/cluster/task_outcome.hpp"
#include "cubepack/jobs/atomic_file.hpp"
#include "cubepack/jobs/job_config.hpp"
#include "cubepack/jobs/result_files.hpp"
#include "cubepack/server/progress_record_json.hpp"

namespace cubepack::server {

namespace {

using Clock = std::chrono::steady_clock;
// How often Slurm is asked whether it can be reached while the executor has no jobs.
constexpr auto kIdleCheckInterval = std::chrono::seconds(10);

PackingJob packingJobOf(const JobRecord& job) {
  JobParse parse = parseJobConfig(nlohmann::json::parse(job.job_json));
  if (!parse.ok() || !parse.config.isPackingJob())
    throw std::runtime_error("the stored job " + job.id + " no longer reads as a vibrated-packing job");
  return parse.config.packing().job;
}

int threadsOf(const JobRecord& job) {
  JobParse parse = parseJobConfig(nlohmann::json::parse(job.job_json));
  return parse.ok() ? parse.config.simulation().threads : 1;
}

/// The loose density the job's summary.json gives (the analysed one, as a local run reports it).
std::optional<double> summaryLooseDensity(const std::filesystem::path& folder) {
  std::ifstream in(folder / result_file::kSummary);
  if (!in) return std::nullopt;
  try {
    const auto summary = nlohmann::json::parse(in);
    const auto& solid = summary.at("loose_density").at("solid");
    if (solid.is_number()) return solid.get<double>();
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

}  // namespace

SlurmExecutor::SlurmExecutor(JobStore& store, ProgressHub& hub, ServerLog& log, SlurmExecutorSettings settings)
    : store_(store), hub_(hub), log_(log), settings_(std::move(settings)) {
  std::filesystem::create_directories(settings_.jobs_dir);
  std::filesystem::create_directories(settings_.scripts_dir);
}

SlurmExecutor::~SlurmExecutor() { shutdown(); }

void SlurmExecutor::track(const JobRecord& job) {
  jobs_[job.id] = std::make_unique<Tracked>(*job.slurm_job, hub_.open(job.id),
                                            SeriesFollower(settings_.jobs_dir / job.id / result_file::kSeries),
                                            ProgressTracker(packingJobOf(job)), job.study && job.study->isPour());
}

void SlurmExecutor::attach(const JobRecord& job) {
  std::lock_guard lock(mutex_);
  track(job);
  log_.write("job", {{"id", job.id}, {"slurm_job", *job.slurm_job}, {"attached", true}});
}

void SlurmExecutor::start(std::function<void(const std::string& id)> ended) {
  ended_ = std::move(ended);
  poller_ = std::thread([this] { pollLoop(); });
}

std::string SlurmExecutor::submitScript(const std::string& name, const std::vector<cluster::BatchTask>& tasks,
                                        int threads, const std::vector<std::string>& arguments) {
  const auto script = settings_.scripts_dir / (name + "." + std::to_string(scripts_++) + ".sh");
  writeTextAtomically(script, cluster::batchScript(settings_.batch, name, tasks, threads, settings_.scripts_dir));
  try {
    return slurm_.submit(script, arguments);
  } catch (const cluster::SlurmError& e) {
    std::error_code ec;
    std::filesystem::remove(script, ec);  // one script per submission that Slurm took
    throw ExecutorUnavailable(e.what());
  }
}

void SlurmExecutor::submit(const std::vector<JobRecord>& jobs) {
  if (jobs.empty()) return;
  std::vector<cluster::BatchTask> tasks;
  int threads = 1;
  for (const JobRecord& job : jobs) {
    const auto folder = settings_.jobs_dir / job.id;
    std::filesystem::create_directories(folder);
    // The job's filled-in document, as the node's `cubepack run` reads it (and writes it back the same).
    if (!std::filesystem::exists(folder / result_file::kCheckpoint))
      writeTextAtomically(folder / result_file::kJob, nlohmann::json::parse(job.job_json).dump(2) + "\n");
    std::filesystem::remove(folder / cluster::kExitRecord);
    cluster::BatchTask task{folder, false, std::nullopt};
    if (job.study) {
      task.pour_only = job.study->isPour();
      if (job.study->after) task.pour_from = settings_.jobs_dir / *job.study->after / result_file::kLoose;
    }
    tasks.push_back(task);
    const int t = threadsOf(job);
    threads = t <= 0 || threads <= 0 ? 0 : std::max(threads, t);
  }
  // A study's jobs go as one array (also a study of one); a lone job as a plain batch job.
  const bool array = jobs.front().study.has_value();
  std::vector<std::string> arguments;
  if (array) arguments.push_back(cluster::arrayOption(jobs.size(), settings_.array_at_once));
  const std::string name = array ? jobs.front().study->study_id.substr(0, 8) + (jobs.front().study->isPour() ? "-pours" : "-members")
                                 : jobs.front().name;
  std::string slurm_id;
  try {
    slurm_id = submitScript(array ? name : jobs.front().id, tasks, threads, arguments);
  } catch (const ExecutorUnavailable& e) {
    std::lock_guard lock(mutex_);
    unreachable_ = std::string("Slurm cannot be reached: ") + e.what();
    throw;
  }
  std::lock_guard lock(mutex_);
  unreachable_.reset();
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    JobRecord job = jobs[i];
    job.slurm_job = array ? slurm_id + "_" + std::to_string(i) : slurm_id;
    store_.setSlurmJob(job.id, job.slurm_job);
    track(job);
    log_.write("job", {{"id", job.id}, {"status", "submitted"}, {"slurm_job", *job.slurm_job}, {"threads", threads},
                       {"sbatch", arguments}});
  }
  wake_.notify_all();
}

bool SlurmExecutor::cancel(const std::string& id) {
  std::string slurm_id;
  {
    std::lock_guard lock(mutex_);
    const auto it = jobs_.find(id);
    if (it == jobs_.end()) return false;
    it->second->cancel_asked = true;
    slurm_id = it->second->slurm_id;
  }
  try {
    slurm_.cancel(slurm_id);
  } catch (const cluster::SlurmError& e) {
    // Asked again at each poll until Slurm answers.
    log_.write("error", {{"id", id}, {"slurm_job", slurm_id}, {"error", e.what()}});
  }
  wake_.notify_all();
  return true;
}

std::optional<JobProgress> SlurmExecutor::liveProgress(const std::string& id) {
  std::lock_guard lock(mutex_);
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) return std::nullopt;
  return it->second->tracker.progress();
}

std::size_t SlurmExecutor::running() {
  std::lock_guard lock(mutex_);
  return jobs_.size();
}

std::optional<std::string> SlurmExecutor::unavailable() {
  // As the poller last found it: a Slurm command that cannot reach its controller takes up to a minute, too
  // long to wait for in a request.
  std::lock_guard lock(mutex_);
  return unreachable_;
}

void SlurmExecutor::shutdown() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (poller_.joinable()) poller_.join();
}

void SlurmExecutor::pollLoop() {
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      wake_.wait_for(lock, settings_.poll, [&] { return stopping_; });
      if (stopping_) return;
      // Without jobs, Slurm is still asked now and then, so that a submission finds out it cannot be reached.
      if (jobs_.empty() && Clock::now() - last_contact_ < kIdleCheckInterval) continue;
      last_contact_ = Clock::now();
    }
    try {
      pollOnce();
    } catch (const std::exception& e) {
      log_.write("error", {{"error", std::string("polling Slurm: ") + e.what()}});
    }
  }
}

void SlurmExecutor::follow(const std::string& id, Tracked& job) {
  job.series.poll([&](long seq, const ProgressRecord& r) {
    job.tracker.add(r);
    job.channel->publish(seq, progressRecordJson(r, seq).dump());
  });
  const JobProgress& p = job.tracker.progress();
  if (p.records > 0 && (p.phase != job.saved_phase || Clock::now() - job.last_saved >= kProgressSaveInterval)) {
    store_.setProgress(id, p);
    job.saved_phase = p.phase;
    job.last_saved = Clock::now();
  }
}

void SlurmExecutor::finish(const std::string& id, Tracked& job, JobStatus status, const std::optional<std::string>& error) {
  const auto folder = settings_.jobs_dir / id;
  follow(id, job);
  JobProgress final_progress = job.tracker.progress();
  if (status == JobStatus::Done) {
    final_progress.fraction = 1;
    if (const auto loose = summaryLooseDensity(folder)) final_progress.loose_density = loose;
    else if (job.pour && final_progress.density) final_progress.loose_density = final_progress.density;
  }
  if (status == JobStatus::Cancelled) {
    // As a local cancel: nothing is left to resume from.
    std::error_code ec;
    std::filesystem::remove(folder / result_file::kCheckpoint, ec);
  }
  store_.setProgress(id, final_progress);
  store_.setStatus(id, status, error);
  job.channel.reset();
  hub_.close(id, statusName(status));
  nlohmann::json fields = {{"id", id}, {"status", statusName(status)}, {"slurm_job", job.slurm_id}};
  if (error) fields["error"] = *error;
  log_.write("job", fields);
}

void SlurmExecutor::again(const std::string& id, Tracked& job, const std::string& why) {
  try {
    slurm_.requeue(job.slurm_id);
    log_.write("job", {{"id", id}, {"status", "requeued"}, {"slurm_job", job.slurm_id}, {"why", why}});
    return;
  } catch (const cluster::SlurmError& e) {
    log_.write("job", {{"id", id}, {"slurm_job", job.slurm_id}, {"requeue_refused", e.what()}});
    // Refused because it is queued again already (requeued by Slurm after a node failure, or by an
    // administrator, since the last poll): it runs again under its own id, and a second submission would run
    // the same task twice in one folder.
    const auto now = slurm_.jobs();
    const auto found = now.find(job.slurm_id);
    if (found != now.end() && cluster::isActiveState(found->second.state)) return;
  }
  // Slurm forgets a job some minutes after its end (MinJobAge): a new submission runs the same script.
  const auto record = store_.find(id);
  if (!record) return;
  cluster::BatchTask task{settings_.jobs_dir / id, record->study && record->study->isPour(), std::nullopt};
  if (record->study && record->study->after)
    task.pour_from = settings_.jobs_dir / *record->study->after / result_file::kLoose;
  job.slurm_id = submitScript(id, {task}, threadsOf(*record), {});
  store_.setSlurmJob(id, job.slurm_id);
  log_.write("job", {{"id", id}, {"status", "submitted"}, {"slurm_job", job.slurm_id}, {"why", why}});
}

void SlurmExecutor::pollOnce() {
  std::map<std::string, cluster::SlurmJobState> states;
  try {
    states = slurm_.jobs();
  } catch (const cluster::SlurmError& e) {
    std::lock_guard lock(mutex_);
    if (!unreachable_) log_.write("error", {{"error", std::string("Slurm cannot be reached: ") + e.what()}});
    unreachable_ = std::string("Slurm cannot be reached: ") + e.what();
    return;
  }
  std::vector<std::string> ended;
  {
    std::lock_guard lock(mutex_);
    if (unreachable_) log_.write("slurm", {{"reachable", true}});
    unreachable_.reset();
    for (auto it = jobs_.begin(); it != jobs_.end();) {
      const std::string& id = it->first;
      Tracked& job = *it->second;
      const auto folder = settings_.jobs_dir / id;
      const auto found = states.find(job.slurm_id);
      const std::optional<std::string> state =
          found == states.end() ? std::nullopt : std::optional<std::string>(found->second.state);
      const cluster::ExitRecord record = cluster::readExitRecord(folder);
      cluster::TaskVerdict verdict = cluster::taskVerdict(state, record);
      if (job.cancel_asked && verdict != cluster::TaskVerdict::Active && verdict != cluster::TaskVerdict::Done)
        verdict = cluster::TaskVerdict::Cancelled;
      std::optional<JobStatus> end;
      std::optional<std::string> error;
      const auto tail = [&] {
        const std::string t = cluster::logTail(folder);
        return t.empty() ? std::string() : "; the end of " + (folder / cluster::kTaskLog).string() + ":\n" + t;
      };
      try {
        switch (verdict) {
          case cluster::TaskVerdict::Active: {
            follow(id, job);
            const auto stored = store_.find(id);
            if (state == "RUNNING" && stored && stored->status != JobStatus::Running) {
              store_.setStatus(id, JobStatus::Running);
              log_.write("job", {{"id", id}, {"status", "running"}, {"slurm_job", job.slurm_id}});
              ended.push_back(id);  // a change the queue passes on (the study service follows it)
            }
            if (job.cancel_asked) slurm_.cancel(job.slurm_id);  // asked while Slurm could not be reached
            break;
          }
          case cluster::TaskVerdict::Done:
            end = JobStatus::Done;
            break;
          case cluster::TaskVerdict::BadInput:
            end = JobStatus::Failed;
            error = "the job's input was refused (exit 2, not retried)" + tail();
            break;
          case cluster::TaskVerdict::Retry:
            again(id, job, "exit 1: tried once more");
            break;
          case cluster::TaskVerdict::Failed:
            end = JobStatus::Failed;
            error = "Slurm job " + job.slurm_id + " failed" +
                    (record.last_exit ? " (exit " + std::to_string(*record.last_exit) + ")" : std::string()) +
                    (record.failures > 1 ? ", also when tried again" : "") +
                    (record.attempts == 0 ? ": it never started (state " + state.value_or("unknown to Slurm") + ")"
                                          : std::string()) +
                    tail();
            break;
          case cluster::TaskVerdict::Resume:
            again(id, job, "stopped by " + state.value_or("a signal") + ": resumes from its checkpoint");
            break;
          case cluster::TaskVerdict::Cancelled:
            end = JobStatus::Cancelled;
            if (!job.cancel_asked) error = "cancelled in Slurm (scancel of job " + job.slurm_id + ")";
            break;
        }
      } catch (const ExecutorUnavailable& e) {
        log_.write("error", {{"id", id}, {"error", e.what()}});  // tried again at the next poll
      } catch (const cluster::SlurmError& e) {
        log_.write("error", {{"id", id}, {"error", e.what()}});
      }
      if (end) {
        finish(id, job, *end, error);
        ended.push_back(id);
        it = jobs_.erase(it);
      } else {
        ++it;
      }
    }
  }
  for (const auto& id : ended)
    if (ended_) ended_(id);
}

}  // namespace cubepack::server
