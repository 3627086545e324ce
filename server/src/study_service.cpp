#include "cubepack/server/study_service.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <cmath>
#include <limits>

#include "cubepack/jobs/atomic_file.hpp"
#include "cubepack/jobs/json_number.hpp"
#include "cubepack/jobs/study_pictures.hpp"
#include "cubepack/jobs/study_plan.hpp"
#include "cubepack/jobs/study_runner.hpp"
#include "cubepack/server/job_id.hpp"
#include "cubepack/server/job_object_json.hpp"
#include "cubepack/server/utc_time.hpp"

namespace cubepack::server {

namespace {

using nlohmann::json;

constexpr const char* kStudyFile = "study.json";
constexpr const char* kMembersTable = "members.csv";
constexpr const char* kSummaryTable = "summary.csv";
constexpr const char* kSummaryJson = "summary.json";

/// The hub's channel of a study (job ids and study ids are both UUIDs; the prefix keeps them apart).
std::string channelKey(const std::string& study_id) { return "study:" + study_id; }

/// Limits that let any stored study read again: it kept the server's limits when it was submitted.
StudyLimits storedStudyLimits() {
  StudyLimits limits;
  limits.max_members = std::numeric_limits<int>::max();
  limits.job.max_particles = std::numeric_limits<int>::max();
  limits.job.max_simulated_time = std::numeric_limits<double>::infinity();
  limits.job.max_element_spheres = std::numeric_limits<long>::max();
  limits.job.max_memory_bytes = std::numeric_limits<double>::infinity();
  limits.job.max_sphere_steps = std::numeric_limits<double>::infinity();
  return limits;
}

MemberStatus memberStatusOf(JobStatus status) {
  switch (status) {
    case JobStatus::Queued: return MemberStatus::Queued;
    case JobStatus::Running: return MemberStatus::Running;
    case JobStatus::Done: return MemberStatus::Done;
    case JobStatus::Failed: return MemberStatus::Failed;
    case JobStatus::Cancelled: return MemberStatus::Cancelled;
  }
  return MemberStatus::Failed;
}


json valuesJson(const StudyConfig& config, const std::vector<json>& values) {
  json out = json::object();
  for (std::size_t k = 0; k < config.axes.size() && k < values.size(); ++k) out[config.axes[k].field] = values[k];
  return out;
}

json countsJson(const std::vector<JobRecord>& jobs) {
  int members = 0, pours = 0, pours_done = 0;
  std::map<std::string, int> by_status;
  for (const JobRecord& job : jobs) {
    if (!job.study) continue;
    if (job.study->isPour()) {
      ++pours;
      pours_done += job.status == JobStatus::Done;
    } else {
      ++members;
      ++by_status[statusName(job.status)];
    }
  }
  json counts = {{"members", members}, {"pours", pours}, {"pours_done", pours_done}};
  for (const char* s : {"queued", "running", "done", "failed", "cancelled"}) counts[s] = by_status[s];
  return counts;
}

/// The study's status read from its jobs: queued until one starts, running until all have ended, then
/// cancelled (when a cancel was asked), done (when some member is done) or failed.
std::string studyStatus(const StudyRecord& study, const std::vector<JobRecord>& jobs) {
  const bool ended = std::all_of(jobs.begin(), jobs.end(), [](const JobRecord& j) { return isFinished(j.status); });
  if (ended) {
    if (study.cancelled_at) return "cancelled";
    const bool some_done = std::any_of(jobs.begin(), jobs.end(), [](const JobRecord& j) {
      return j.study && !j.study->isPour() && j.status == JobStatus::Done;
    });
    return some_done ? "done" : "failed";
  }
  const bool started =
      std::any_of(jobs.begin(), jobs.end(), [](const JobRecord& j) { return j.status != JobStatus::Queued || j.started_at; });
  return started ? "running" : "queued";
}

bool ended(const std::vector<JobRecord>& jobs) {
  return std::all_of(jobs.begin(), jobs.end(), [](const JobRecord& j) { return isFinished(j.status); });
}


}  // namespace

StudyService::StudyService(JobStore& store, JobQueue& queue, ProgressHub& hub, ServerLog& log,
                           StudyServiceSettings settings)
    : store_(store), queue_(queue), hub_(hub), log_(log), settings_(std::move(settings)) {}

bool StudyService::isStudyFileName(std::string_view name) {
  if (name == kStudyFile || name == kMembersTable || name == kSummaryTable || name == kSummaryJson) return true;
  // The pictures: <chart>.png, named from the axes' labels (letters, digits, '_', '.', '-').
  if (name.size() < 5 || !name.ends_with(".png") || name.find("..") != std::string_view::npos) return false;
  if (!std::isalnum(static_cast<unsigned char>(name[0]))) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-';
  });
}

json StudyService::filesJson(const std::string& id) const {
  json files = json::array();
  std::error_code ec;
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(folder(id), ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file(ec) && isStudyFileName(name)) names.push_back(name);
  }
  // The tables first, in the order a reader wants them, then the pictures by name.
  auto rank = [](const std::string& n) {
    const char* order[] = {kSummaryJson, kSummaryTable, kMembersTable, kStudyFile};
    for (int i = 0; i < 4; ++i)
      if (n == order[i]) return i;
    return 4;
  };
  std::sort(names.begin(), names.end(), [&](const std::string& a, const std::string& b) {
    return rank(a) != rank(b) ? rank(a) < rank(b) : a < b;
  });
  for (const auto& name : names) {
    const auto size = std::filesystem::file_size(folder(id) / name, ec);
    if (ec) continue;
    files.push_back({{"name", name}, {"size", size}, {"url", "/api/studies/" + id + "/files/" + name}});
  }
  return files;
}

void StudyService::start() {
  for (const StudyRecord& study : store_.allStudies()) {
    const auto events = store_.studyEvents(study.id);
    // A study that ended has "study" for the kind of its last record.
    const bool closed = !events.empty() && json::parse(events.back(), nullptr, false).value("kind", "") == "study";
    if (closed && ended(store_.jobsOfStudy(study.id))) continue;
    std::lock_guard lock(mutex_);
    try {
      // What changed between a job's last change and the server's end is told first.
      if (Live* taken_up = live(study.id)) finishIfEnded(*taken_up, catchUp(*taken_up));
    } catch (const std::exception& e) {
      log_.write("error", {{"study", study.id}, {"error", std::string("cannot take the study up again: ") + e.what()}});
    }
  }
}

StudyService::Live* StudyService::live(const std::string& id) {
  if (const auto it = live_.find(id); it != live_.end()) return it->second.get();
  const auto record = store_.findStudy(id);
  if (!record) return nullptr;
  auto study = std::make_unique<Live>();
  study->record = *record;
  study->parse = parseStudyText(record->study_json, storedStudyLimits());
  if (!study->parse.ok())
    throw std::runtime_error("the stored study no longer reads: " + toString(study->parse.errors.front()));
  const auto jobs = store_.jobsOfStudy(id);
  std::map<std::string, std::string> pour_name;  // pour job id -> pour name
  for (const JobRecord& job : jobs)
    if (job.study && job.study->isPour()) pour_name[job.id] = job.study->name;
  const auto& members = study->parse.members;
  study->pour_names.assign(members.size(), "");
  for (const StudyMember& m : members) study->rows.push_back(pendingRow(m, "", MemberStatus::Queued));
  for (const JobRecord& job : jobs) {
    if (!job.study || job.study->isPour()) continue;
    const auto index = static_cast<std::size_t>(job.study->member);
    if (index >= members.size()) continue;
    if (job.study->after) study->pour_names[index] = pour_name[*job.study->after];
    update(*study, job);
  }
  // Each job was queued when the study was submitted (the first record says so); its records tell the rest.
  for (const JobRecord& job : jobs) study->published[job.id] = statusName(JobStatus::Queued);
  const auto events = store_.studyEvents(id);
  study->channel = hub_.open(channelKey(id));
  for (const auto& text : events) {
    study->channel->publish(study->next_seq++, text);
    const json event = json::parse(text, nullptr, false);
    if (event.is_object() && event.contains("job")) study->published[event["job"]] = event.value("status", "");
  }
  return live_.emplace(id, std::move(study)).first->second.get();
}

void StudyService::update(Live& study, const JobRecord& job) {
  const auto index = static_cast<std::size_t>(job.study->member);
  const StudyMember& member = study.parse.members.at(index);
  const std::string& pour = study.pour_names[index];
  MemberRow& row = study.rows[index];
  const MemberStatus status = memberStatusOf(job.status);
  if (status == MemberStatus::Done) {
    try {
      row = memberRow(member, pour, readFinishedJob(settings_.jobs_dir / job.id, member.job));
    } catch (const std::exception& e) {
      row = pendingRow(member, pour, MemberStatus::Failed, std::string("its results cannot be read: ") + e.what());
    }
  } else {
    row = pendingRow(member, pour, status, job.error.value_or(""));
  }
}

void StudyService::publish(Live& study, json record) {
  const long seq = study.next_seq++;
  record["seq"] = seq;
  const std::string text = record.dump();
  try {
    store_.appendStudyEvent(study.record.id, seq, text);
  } catch (const StoreFull&) {
    // The watchers still get it; a server restarted before the disk has room again starts the stream from
    // what was stored.
  }
  study.channel->publish(seq, text);
}

void StudyService::writeTables(const Live& study) {
  const auto dir = folder(study.record.id);
  std::filesystem::create_directories(dir);
  writeMembersCsv(dir / kMembersTable, study.parse.config, study.rows);
  const StudySummary summary = summarizeStudy(study.parse, study.rows);
  writeSummaryCsv(dir / kSummaryTable, study.parse.config, summary);
  writeTextAtomically(dir / kSummaryJson, summaryJson(study.parse.config, summary).dump(2) + "\n");
}

void StudyService::finishIfEnded(Live& study, const std::vector<JobRecord>& jobs) {
  if (!ended(jobs)) return;
  const std::string id = study.record.id;
  const StudyRecord record = store_.findStudy(id).value_or(study.record);
  const std::string status = studyStatus(record, jobs);
  writeTables(study);
  const StudySummary summary = summarizeStudy(study.parse, study.rows);
  std::vector<std::string> pictures;
  if (status != "failed") pictures = writeStudyPictures(folder(id), study.parse, study.rows, summary);
  const json summary_json = summaryJson(study.parse.config, summary);
  publish(study, {{"kind", "study"},
                  {"status", status},
                  {"counts", countsJson(jobs)},
                  {"rlp", summary_json.contains("rlp") ? summary_json["rlp"] : json(nullptr)},
                  {"rcp", summary_json.contains("rcp") ? summary_json["rcp"] : json(nullptr)},
                  {"pictures", pictures}});
  hub_.close(channelKey(id), status);
  log_.write("study", {{"id", id}, {"status", status}});
  live_.erase(id);
}

StudyService::Submitted StudyService::submit(std::string_view body, const StudyLimits& limits) {
  Submitted out;
  StudyParse parse = parseStudyText(body, limits);
  if (!parse.ok()) {
    out.errors = std::move(parse.errors);
    return out;
  }
  const StudyPlan plan = planStudy(parse);
  StudyRecord record;
  record.id = newJobId();
  record.name = parse.config.name;
  record.study_json = toJson(parse.config).dump();
  record.created_at = utcNow();

  std::vector<JobRecord> jobs;
  std::vector<std::string> pour_ids;
  for (const StudyPour& pour : plan.pours) {
    JobRecord job;
    job.id = newJobId();
    job.name = parse.config.name + "/pours/" + pour.name;
    json document = toJson(plan.jobs[pour.member]);
    document["name"] = job.name;
    job.job_json = document.dump();
    job.created_at = record.created_at;
    job.study = StudyPart{record.id, -1, pour.name, std::nullopt};
    pour_ids.push_back(job.id);
    jobs.push_back(std::move(job));
  }
  for (const StudyMember& member : parse.members) {
    JobRecord job;
    job.id = newJobId();
    job.name = member.job.name;
    job.job_json = toJson(plan.jobs[member.index]).dump();
    job.created_at = record.created_at;
    job.study = StudyPart{record.id, member.index, member.name, pour_ids[plan.pour_of_member[member.index]]};
    jobs.push_back(std::move(job));
  }

  std::lock_guard lock(mutex_);
  // The study's folder first: a job may start (and report) as soon as it is queued.
  std::filesystem::create_directories(folder(record.id));
  writeTextAtomically(folder(record.id) / kStudyFile, toJson(parse.config).dump(2) + "\n");
  const auto result = queue_.submitAll(jobs, [&] { store_.insertStudy(record, jobs); });
  if (result != JobQueue::SubmitResult::Accepted) {
    std::error_code ec;
    std::filesystem::remove_all(folder(record.id), ec);
    out.queue_full = result == JobQueue::SubmitResult::QueueFull;
    if (!out.queue_full) out.unavailable = queue_.unavailable().value_or("the executor cannot take jobs now");
    return out;
  }
  Live* study = live(record.id);
  writeTables(*study);
  publish(*study, {{"kind", "submitted"}, {"status", "queued"}, {"counts", countsJson(jobs)}});
  log_.write("study", {{"id", record.id}, {"name", record.name}, {"jobs", jobs.size()}, {"status", "queued"}});
  out.study = record;
  return out;
}

StudyService::CancelResult StudyService::cancel(const std::string& id) {
  const auto record = store_.findStudy(id);
  if (!record) return CancelResult::Unknown;
  auto jobs = store_.jobsOfStudy(id);
  if (ended(jobs)) return CancelResult::Finished;
  store_.setStudyCancelled(id);
  // Members first, so that none is failed for a pour cancelled under it.
  std::reverse(jobs.begin(), jobs.end());
  for (const JobRecord& job : jobs)
    if (!isFinished(job.status)) queue_.cancel(job.id);
  return CancelResult::Cancelled;
}

void StudyService::jobChanged(const std::string& job_id) {
  const auto job = store_.find(job_id);
  if (!job || !job->study) return;
  const std::string& id = job->study->study_id;
  std::lock_guard lock(mutex_);
  try {
    if (!live_.count(id)) {
      // News of a job that the study's end already took in (its jobs may report after the last one ended).
      const auto events = store_.studyEvents(id);
      const bool closed = !events.empty() && json::parse(events.back(), nullptr, false).value("kind", "") == "study";
      if (closed && ended(store_.jobsOfStudy(id))) return;
    }
    Live* study = live(id);
    if (!study) return;
    finishIfEnded(*study, catchUp(*study));
  } catch (const std::exception& e) {
    log_.write("error", {{"study", id}, {"job", job_id}, {"error", e.what()}});
  }
}

std::vector<JobRecord> StudyService::catchUp(Live& study) {
  auto jobs = store_.jobsOfStudy(study.record.id);
  for (const JobRecord& job : jobs) {
    if (!job.study) continue;
    const std::string status = statusName(job.status);
    if (const auto it = study.published.find(job.id); it != study.published.end() && it->second == status) continue;
    study.published[job.id] = status;
    json record = {{"kind", job.study->isPour() ? "pour" : "member"},
                   {"name", job.study->name},
                   {"job", job.id},
                   {"status", status}};
    if (!job.study->isPour()) {
      update(study, job);
      const auto index = static_cast<std::size_t>(job.study->member);
      const MemberRow& row = study.rows[index];
      const StudyMember& member = study.parse.members[index];
      record["member"] = member.index;
      record["values"] = valuesJson(study.parse.config, member.values);
      record["seed"] = member.seed;
      if (row.status == MemberStatus::Done) {
        json result = json::object();
        const auto& names = memberQuantityNames();
        for (std::size_t q = 0; q < names.size() && q < row.quantities.size(); ++q)
          result[names[q]] = jsonNumber(row.quantities[q]);
        record["result"] = result;
      }
      if (isFinished(job.status)) writeTables(study);
    }
    if (job.error) record["error"] = *job.error;
    record["counts"] = countsJson(jobs);
    publish(study, std::move(record));
  }
  return jobs;
}

std::optional<json> StudyService::studyJson(const std::string& id) {
  const auto record = store_.findStudy(id);
  if (!record) return std::nullopt;
  const auto jobs = store_.jobsOfStudy(id);
  const json document = json::parse(record->study_json, nullptr, false);
  // The axes in the study's order (the document's object keys lose it).
  json axes = json::array();
  const auto ordered = nlohmann::ordered_json::parse(record->study_json, nullptr, false);
  if (ordered.is_object() && ordered.contains("vary") && ordered["vary"].is_object())
    for (const auto& [field, values] : ordered["vary"].items())
      axes.push_back({{"field", field}, {"values", json::parse(values.dump())}});
  json members = json::array(), pours = json::array();
  for (const JobRecord& job : jobs) {
    if (!job.study) continue;
    json entry = {{"name", job.study->name}, {"job", job.id}, {"status", statusName(job.status)},
                  {"url", "/api/jobs/" + job.id}};
    if (job.study->isPour()) {
      pours.push_back(entry);
      continue;
    }
    entry["member"] = job.study->member;
    entry["pour"] = job.study->after.value_or("");
    if (job.error) entry["error"] = *job.error;
    members.push_back(entry);
  }
  const std::string self = "/api/studies/" + id;
  const json summary = readJsonFile(folder(id) / kSummaryJson);
  return json{{"id", record->id},
              {"name", record->name},
              {"status", studyStatus(*record, jobs)},
              {"created_at", record->created_at},
              {"cancelled_at", record->cancelled_at ? json(*record->cancelled_at) : json(nullptr)},
              {"study", document.is_discarded() ? json(nullptr) : document},
              {"axes", axes},
              {"counts", countsJson(jobs)},
              {"pours", pours},
              {"members", members},
              {"summary", summary},
              {"files", filesJson(id)},
              {"links", {{"self", self}, {"progress", self + "/progress"}, {"files", self + "/files/"}}}};
}

json StudyService::listJson() {
  json studies = json::array();
  for (const StudyRecord& record : store_.allStudies())
    if (auto study = studyJson(record.id)) studies.push_back(std::move(*study));
  return studies;
}

std::shared_ptr<ProgressChannel> StudyService::channel(const std::string& id) {
  std::lock_guard lock(mutex_);
  const auto it = live_.find(id);
  return it == live_.end() ? nullptr : it->second->channel;
}

std::vector<json> StudyService::records(const std::string& id) {
  std::vector<json> out;
  for (const auto& text : store_.studyEvents(id)) out.push_back(json::parse(text, nullptr, false));
  return out;
}

std::optional<std::string> StudyService::endStatus(const std::string& id) {
  const auto record = store_.findStudy(id);
  if (!record) return std::nullopt;
  const auto jobs = store_.jobsOfStudy(id);
  if (!ended(jobs)) return std::nullopt;
  return studyStatus(*record, jobs);
}

}  // namespace cubepack::server
