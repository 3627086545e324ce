#include "cubepack/jobs/study_runner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <optional>
#include <thread>

#include "cubepack/io/result_file.hpp"
#include "cubepack/jobs/atomic_file.hpp"
#include "cubepack/jobs/packing_job_runner.hpp"
#include "cubepack/jobs/result_files.hpp"
#include "cubepack/jobs/study_pictures.hpp"
#include "cubepack/jobs/study_plan.hpp"

namespace cubepack {

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

/// A pour of the plan as this run sees it.
struct Pour {
  std::string name;
  const StudyMember* first = nullptr;   ///< whose job makes it
  std::filesystem::path folder;
  enum class State { Waiting, Running, Done, Failed } state = State::Waiting;
  std::string error;
};

struct MemberTask {
  const StudyMember* member = nullptr;
  int pour = 0;
  std::filesystem::path folder;
  MemberRow row;
  bool started = false;
};

bool pourDone(const std::filesystem::path& folder) {
  const auto loose = folder / result_file::kLoose;
  if (!std::filesystem::exists(loose)) return false;
  return readResultFile(loose).checkpoint.has_value();
}


}  // namespace

PackingResult readFinishedJob(const std::filesystem::path& folder, const JobConfig& job) {
  const ResultFile result = readResultFile(folder / result_file::kResult);
  const ResultFile loose = readResultFile(folder / result_file::kLoose);
  PackingJob filled = job.packing().job;
  const analysis::AnalysisSettings settings = jobAnalysisSettings(filled);
  PackingResult r;
  r.final_packing = analysis::analyzePacking(result.snapshot, settings);
  r.loose = analysis::analyzePacking(loose.snapshot, settings);
  r.series = result.series;
  r.steps = r.series.empty() ? 0 : r.series.back().step;
  const auto document = nlohmann::json::parse(result.job_json);
  r.time_step = document.value("time_step", 0.0);
  if (result.checkpoint) {
    r.settle_timed_out = result.checkpoint->protocol.settle_timed_out;
    r.wall_time = nlohmann::json::parse(result.checkpoint->runner_state).value("wall_time", 0.0);
  }
  return r;
}

void prepareStudyFolder(const StudyParse& study, const std::filesystem::path& out) {
  std::filesystem::create_directories(out / "members");
  std::filesystem::create_directories(out / "pours");
  const std::string study_json = toJson(study.config).dump(2) + "\n";
  const auto study_path = out / "study.json";
  if (std::filesystem::exists(study_path)) {
    std::ifstream in(study_path);
    const auto stored = nlohmann::ordered_json::parse(in, nullptr, false);
    auto without = [](nlohmann::ordered_json j) {
      if (j.is_object()) j.erase("version");
      return j;
    };
    if (stored.is_discarded() || without(stored) != without(nlohmann::ordered_json::parse(study_json)))
      throw std::runtime_error(out.string() + " holds another study (its study.json differs); give another --out");
  } else {
    writeTextAtomically(study_path, study_json);
  }
}

StudyRunOutcome runStudy(const StudyParse& study, const StudyRunOptions& options) {
  const auto& out = options.out;
  prepareStudyFolder(study, out);
  const StudyPlan plan = planStudy(study, options.threads);
  const std::vector<JobConfig>& jobs = plan.jobs;
  std::vector<Pour> pours;
  for (const StudyPour& planned : plan.pours) {
    Pour p;
    p.name = planned.name;
    p.first = &study.members[planned.member];
    p.folder = out / "pours" / p.name;
    if (pourDone(p.folder)) p.state = Pour::State::Done;
    pours.push_back(std::move(p));
  }
  std::vector<MemberTask> tasks;
  for (const StudyMember& m : study.members) {
    MemberTask t;
    t.member = &m;
    t.pour = plan.pour_of_member[m.index];
    t.folder = out / "members" / m.name;
    tasks.push_back(std::move(t));
  }
  for (MemberTask& t : tasks) {
    t.row = pendingRow(*t.member, pours[t.pour].name, MemberStatus::Queued);
    if (std::filesystem::exists(t.folder / result_file::kResult)) {
      t.row = memberRow(*t.member, pours[t.pour].name, readFinishedJob(t.folder, jobs[t.member->index]));
      t.started = true;
    }
  }

  const int parallel =
      options.parallel > 0 ? options.parallel : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::mutex mutex;
  std::condition_variable changed;
  const auto started = Clock::now();
  double finished_wall = 0;  // wall time of the members finished in this run (s)
  int finished_here = 0;
  std::atomic<bool> stopped{false};
  auto rows = [&] {
    std::vector<MemberRow> r;
    for (const MemberTask& t : tasks) r.push_back(t.row);
    return r;
  };
  auto progress = [&] {  // under the lock
    StudyProgress p;
    p.members = static_cast<int>(tasks.size());
    for (const MemberTask& t : tasks) {
      p.done += t.row.status == MemberStatus::Done;
      p.failed += t.row.status == MemberStatus::Failed;
      p.running += t.row.status == MemberStatus::Running;
      p.queued += t.row.status == MemberStatus::Queued;
    }
    p.pours = static_cast<int>(pours.size());
    for (const Pour& q : pours) {
      p.pours_done += q.state == Pour::State::Done;
      p.pours_running += q.state == Pour::State::Running;
    }
    p.elapsed = seconds(Clock::now() - started);
    if (finished_here > 0) p.eta = finished_wall / finished_here * (p.queued + p.running / 2.0) / parallel;
    return p;
  };
  auto report = [&](const MemberTask* t) {  // under the lock
    if (t && options.on_member) options.on_member(t->row);
    if (options.on_progress) options.on_progress(progress());
  };
  auto saveTables = [&] {  // under the lock
    const auto r = rows();
    writeMembersCsv(out / "members.csv", study.config, r);
    const StudySummary summary = summarizeStudy(study, r);
    writeSummaryCsv(out / "summary.csv", study.config, summary);
    writeTextAtomically(out / "summary.json", summaryJson(study.config, summary).dump(2) + "\n");
  };
  {
    std::lock_guard lock(mutex);
    saveTables();
    report(nullptr);
  }

  // Asked by every running job before each of its steps: no lock, just a flag.
  auto stopRequested = [&] {
    if (!stopped && options.stop_requested && options.stop_requested()) stopped = true;
    return stopped.load();
  };

  // A worker takes the first pour that waits, else the first member whose pour is done.
  auto worker = [&] {
    std::unique_lock lock(mutex);
    while (!stopped) {
      Pour* pour = nullptr;
      MemberTask* task = nullptr;
      bool pending = false;
      for (Pour& p : pours)
        if (p.state == Pour::State::Waiting) {
          pour = &p;
          break;
        }
      if (!pour) {
        for (MemberTask& t : tasks) {
          if (t.started) continue;
          const Pour& p = pours[t.pour];
          if (p.state == Pour::State::Done || p.state == Pour::State::Failed) {
            task = &t;
            break;
          }
          pending = true;
        }
      }
      if (!pour && !task) {
        const bool running = std::any_of(pours.begin(), pours.end(), [](const Pour& p) { return p.state == Pour::State::Running; });
        if (!pending || !running) return;
        changed.wait(lock);
        continue;
      }
      if (pour) {
        pour->state = Pour::State::Running;
        report(nullptr);
        const JobConfig& job = jobs[pour->first->index];
        lock.unlock();
        std::string error;
        bool poured = false;
        try {
          PackingRunOptions run;
          run.out = pour->folder;
          run.resume = std::filesystem::exists(pour->folder / result_file::kCheckpoint);
          run.pour_only = true;
          run.stop_requested = stopRequested;
          poured = runPackingJob(job, run).poured;
        } catch (const std::exception& e) {
          error = e.what();
        }
        lock.lock();
        pour->state = poured ? Pour::State::Done : error.empty() ? Pour::State::Waiting : Pour::State::Failed;
        pour->error = error;
        report(nullptr);
        changed.notify_all();
        continue;
      }
      task->started = true;
      const Pour& p = pours[task->pour];
      if (p.state == Pour::State::Failed) {
        task->row = pendingRow(*task->member, p.name, MemberStatus::Failed, "its pour failed: " + p.error);
        saveTables();
        report(task);
        continue;
      }
      task->row.status = MemberStatus::Running;
      saveTables();  // members.csv shows the member running, not queued, while it runs
      report(task);
      const JobConfig& job = jobs[task->member->index];
      lock.unlock();
      std::optional<PackingResult> result;
      std::string error;
      const auto member_started = Clock::now();
      try {
        PackingRunOptions run;
        run.out = task->folder;
        run.resume = std::filesystem::exists(task->folder / result_file::kCheckpoint);
        if (!run.resume) run.pour_from = p.folder / result_file::kLoose;
        run.stop_requested = stopRequested;
        result = runPackingJob(job, run).result;
      } catch (const std::exception& e) {
        error = e.what();
      }
      lock.lock();
      if (result) {
        task->row = memberRow(*task->member, p.name, *result);
        finished_wall += seconds(Clock::now() - member_started);
        ++finished_here;
      } else if (!error.empty()) {
        task->row = pendingRow(*task->member, p.name, MemberStatus::Failed, error);
      } else {
        task->row.status = MemberStatus::Queued;  // stopped: resumes from its checkpoint next time
        task->started = false;
      }
      saveTables();
      report(task);
    }
  };
  std::vector<std::thread> workers;
  for (int i = 0; i < parallel; ++i) workers.emplace_back(worker);
  for (auto& w : workers) w.join();

  StudyRunOutcome outcome;
  std::lock_guard lock(mutex);
  outcome.rows = rows();
  outcome.summary = summarizeStudy(study, outcome.rows);
  outcome.finished = std::all_of(outcome.rows.begin(), outcome.rows.end(), [](const MemberRow& r) {
    return r.status == MemberStatus::Done || r.status == MemberStatus::Failed;
  });
  saveTables();
  if (outcome.finished) writeStudyPictures(out, study, outcome.rows, outcome.summary);
  return outcome;
}

}  // namespace cubepack
