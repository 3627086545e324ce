#include "cubepack/server/job_store.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <stdexcept>

#include "cubepack/server/utc_time.hpp"

namespace cubepack::server {

namespace {

// seq keeps the submission order (ids are random); a job's progress columns are its latest record.
constexpr const char* kSchema = R"(
CREATE TABLE IF NOT EXISTS jobs (
  seq INTEGER PRIMARY KEY AUTOINCREMENT,
  id TEXT UNIQUE NOT NULL,
  name TEXT NOT NULL,
  job TEXT NOT NULL,
  status TEXT NOT NULL,
  created_at TEXT NOT NULL,
  started_at TEXT,
  finished_at TEXT,
  error TEXT,
  phase TEXT,
  progress REAL NOT NULL DEFAULT 0,
  time REAL NOT NULL DEFAULT 0,
  density REAL,
  loose_density REAL,
  mean_cn REAL,
  records INTEGER NOT NULL DEFAULT 0
);
CREATE TABLE IF NOT EXISTS studies (
  seq INTEGER PRIMARY KEY AUTOINCREMENT,
  id TEXT UNIQUE NOT NULL,
  name TEXT NOT NULL,
  study TEXT NOT NULL,
  created_at TEXT NOT NULL,
  cancelled_at TEXT
);
CREATE TABLE IF NOT EXISTS study_events (
  study_id TEXT NOT NULL,
  seq INTEGER NOT NULL,
  record TEXT NOT NULL,
  PRIMARY KEY (study_id, seq)
);)";

// Columns added to the jobs table of a database made before them: those that tie a job to its study, and the
// Slurm job (or array task) a job was handed to.
constexpr const char* kAddedColumns[][2] = {{"study_id", "TEXT"},   {"study_member", "INTEGER"}, {"study_part", "TEXT"},
                                            {"after_job", "TEXT"},  {"slurm_job", "TEXT"}};

constexpr const char* kColumns =
    "id, name, job, status, created_at, started_at, finished_at, error, phase, progress, time, density, "
    "loose_density, mean_cn, records, study_id, study_member, study_part, after_job, slurm_job";

constexpr const char* kStudyRecordColumns = "id, name, study, created_at, cancelled_at";

/// A prepared statement that finalizes itself.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK)
      throw std::runtime_error(std::string("jobs.db: ") + sqlite3_errmsg(db));
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  void bind(int i, const std::string& text) { sqlite3_bind_text(stmt_, i, text.c_str(), -1, SQLITE_TRANSIENT); }
  void bind(int i, const std::optional<std::string>& text) {
    if (text) bind(i, *text);
    else sqlite3_bind_null(stmt_, i);
  }
  void bind(int i, double value) { sqlite3_bind_double(stmt_, i, value); }
  void bind(int i, long value) { sqlite3_bind_int64(stmt_, i, value); }
  void bind(int i, const std::optional<long>& value) {
    if (value) bind(i, *value);
    else sqlite3_bind_null(stmt_, i);
  }
  void bind(int i, const std::optional<double>& value) {
    if (value) bind(i, *value);
    else sqlite3_bind_null(stmt_, i);
  }
  /// Next row: true while there is one.
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    const std::string message = std::string("jobs.db: ") + sqlite3_errmsg(db_);
    sqlite3_reset(stmt_);
    if (rc == SQLITE_FULL || sqlite3_extended_errcode(db_) == SQLITE_IOERR_WRITE) throw StoreFull(message);
    throw std::runtime_error(message);
  }
  std::string text(int i) const {
    const auto* p = sqlite3_column_text(stmt_, i);
    return p ? reinterpret_cast<const char*>(p) : "";
  }
  std::optional<std::string> optionalText(int i) const {
    if (sqlite3_column_type(stmt_, i) == SQLITE_NULL) return std::nullopt;
    return text(i);
  }
  std::optional<double> optionalNumber(int i) const {
    if (sqlite3_column_type(stmt_, i) == SQLITE_NULL) return std::nullopt;
    return sqlite3_column_double(stmt_, i);
  }
  double number(int i) const { return sqlite3_column_double(stmt_, i); }
  long integer(int i) const { return static_cast<long>(sqlite3_column_int64(stmt_, i)); }

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

JobRecord readRow(const Statement& s) {
  JobRecord r;
  r.id = s.text(0);
  r.name = s.text(1);
  r.job_json = s.text(2);
  r.status = parseStatus(s.text(3)).value_or(JobStatus::Failed);
  r.created_at = s.text(4);
  r.started_at = s.optionalText(5);
  r.finished_at = s.optionalText(6);
  r.error = s.optionalText(7);
  r.progress.phase = s.optionalText(8);
  r.progress.fraction = s.number(9);
  r.progress.time = s.number(10);
  r.progress.density = s.optionalNumber(11);
  r.progress.loose_density = s.optionalNumber(12);
  r.progress.mean_cn = s.optionalNumber(13);
  r.progress.records = s.integer(14);
  if (const auto study = s.optionalText(15)) {
    r.study = StudyPart{*study, static_cast<int>(s.integer(16)), s.text(17), s.optionalText(18)};
  }
  r.slurm_job = s.optionalText(19);
  return r;
}

StudyRecord readStudyRow(const Statement& s) {
  return StudyRecord{s.text(0), s.text(1), s.text(2), s.text(3), s.optionalText(4)};
}

}  // namespace

JobStore::JobStore(const std::filesystem::path& path) {
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string reason = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error("cannot open " + path.string() + ": " + reason);
  }
  sqlite3_busy_timeout(db_, 5000);
  // WAL with synchronous=NORMAL: a committed change survives the process being killed (only a power loss
  // may take the last transactions), and readers never wait for the writer.
  execute("PRAGMA journal_mode=WAL;");
  execute("PRAGMA synchronous=NORMAL;");
  execute(kSchema);
  addMissingColumns();
}

void JobStore::addMissingColumns() {
  std::vector<std::string> present;
  {
    Statement s(db_, "PRAGMA table_info(jobs)");
    while (s.step()) present.push_back(s.text(1));
  }
  for (const auto& [name, type] : kAddedColumns)
    if (std::find(present.begin(), present.end(), name) == present.end())
      execute(("ALTER TABLE jobs ADD COLUMN " + std::string(name) + " " + type + ";").c_str());
}

JobStore::~JobStore() { sqlite3_close(db_); }

void JobStore::execute(const char* sql) {
  char* message = nullptr;
  const int rc = sqlite3_exec(db_, sql, nullptr, nullptr, &message);
  if (rc != SQLITE_OK) {
    const std::string reason = message ? message : "unknown error";
    sqlite3_free(message);
    if (rc == SQLITE_FULL) throw StoreFull("jobs.db: " + reason);
    throw std::runtime_error("jobs.db: " + reason);
  }
}

void JobStore::insert(const JobRecord& job) {
  std::lock_guard lock(mutex_);
  insertRow(job);
}

void JobStore::insertRow(const JobRecord& job) {
  Statement s(db_, std::string("INSERT INTO jobs (") + kColumns + ") VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  s.bind(1, job.id);
  s.bind(2, job.name);
  s.bind(3, job.job_json);
  s.bind(4, std::string(statusName(job.status)));
  s.bind(5, job.created_at);
  s.bind(6, job.started_at);
  s.bind(7, job.finished_at);
  s.bind(8, job.error);
  s.bind(9, job.progress.phase);
  s.bind(10, job.progress.fraction);
  s.bind(11, job.progress.time);
  s.bind(12, job.progress.density);
  s.bind(13, job.progress.loose_density);
  s.bind(14, job.progress.mean_cn);
  s.bind(15, job.progress.records);
  const auto& part = job.study;
  s.bind(16, part ? std::optional<std::string>(part->study_id) : std::nullopt);
  s.bind(17, part ? std::optional<long>(part->member) : std::nullopt);
  s.bind(18, part ? std::optional<std::string>(part->name) : std::nullopt);
  s.bind(19, part ? part->after : std::nullopt);
  s.bind(20, job.slurm_job);
  s.step();
}

void JobStore::insertStudy(const StudyRecord& study, const std::vector<JobRecord>& jobs) {
  std::lock_guard lock(mutex_);
  execute("BEGIN IMMEDIATE;");
  try {
    Statement s(db_, std::string("INSERT INTO studies (") + kStudyRecordColumns + ") VALUES (?,?,?,?,?)");
    s.bind(1, study.id);
    s.bind(2, study.name);
    s.bind(3, study.study_json);
    s.bind(4, study.created_at);
    s.bind(5, study.cancelled_at);
    s.step();
    for (const JobRecord& job : jobs) insertRow(job);
    execute("COMMIT;");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK;", nullptr, nullptr, nullptr);
    throw;
  }
}

std::optional<StudyRecord> JobStore::findStudy(const std::string& id) {
  std::lock_guard lock(mutex_);
  Statement s(db_, std::string("SELECT ") + kStudyRecordColumns + " FROM studies WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return readStudyRow(s);
}

std::vector<StudyRecord> JobStore::allStudies() {
  std::lock_guard lock(mutex_);
  Statement s(db_, std::string("SELECT ") + kStudyRecordColumns + " FROM studies ORDER BY seq DESC");
  std::vector<StudyRecord> out;
  while (s.step()) out.push_back(readStudyRow(s));
  return out;
}

std::vector<JobRecord> JobStore::jobsOfStudy(const std::string& study_id) {
  std::lock_guard lock(mutex_);
  Statement s(db_, std::string("SELECT ") + kColumns + " FROM jobs WHERE study_id = ? ORDER BY seq");
  s.bind(1, study_id);
  std::vector<JobRecord> out;
  while (s.step()) {
    out.push_back(readRow(s));
    overlay(out.back());
  }
  return out;
}

void JobStore::setStudyCancelled(const std::string& id) {
  std::lock_guard lock(mutex_);
  Statement s(db_, "UPDATE studies SET cancelled_at = COALESCE(cancelled_at, ?) WHERE id = ?");
  s.bind(1, utcNow());
  s.bind(2, id);
  s.step();
}

void JobStore::appendStudyEvent(const std::string& study_id, long seq, const std::string& record) {
  std::lock_guard lock(mutex_);
  Statement s(db_, "INSERT OR IGNORE INTO study_events (study_id, seq, record) VALUES (?,?,?)");
  s.bind(1, study_id);
  s.bind(2, seq);
  s.bind(3, record);
  s.step();
}

std::vector<std::string> JobStore::studyEvents(const std::string& study_id) {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT record FROM study_events WHERE study_id = ? ORDER BY seq");
  s.bind(1, study_id);
  std::vector<std::string> out;
  while (s.step()) out.push_back(s.text(0));
  return out;
}

std::optional<JobRecord> JobStore::find(const std::string& id) {
  std::lock_guard lock(mutex_);
  Statement s(db_, std::string("SELECT ") + kColumns + " FROM jobs WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  JobRecord record = readRow(s);
  overlay(record);
  return record;
}

std::vector<JobRecord> JobStore::all() {
  std::lock_guard lock(mutex_);
  Statement s(db_, std::string("SELECT ") + kColumns + " FROM jobs ORDER BY seq DESC");
  std::vector<JobRecord> out;
  while (s.step()) {
    out.push_back(readRow(s));
    overlay(out.back());
  }
  return out;
}

std::vector<JobRecord> JobStore::withStatus(JobStatus status) {
  std::lock_guard lock(mutex_);
  Statement s(db_, std::string("SELECT ") + kColumns + " FROM jobs ORDER BY seq");
  std::vector<JobRecord> out;
  while (s.step()) {
    JobRecord record = readRow(s);
    overlay(record);
    if (record.status == status) out.push_back(std::move(record));
  }
  return out;
}

void JobStore::setStatus(const std::string& id, JobStatus status, const std::optional<std::string>& error) {
  std::lock_guard lock(mutex_);
  const StatusChange change{status, error, utcNow()};
  flushPending();
  const auto waiting = pending_.find(id);
  if (waiting == pending_.end() || !waiting->second.status) {
    try {
      writeStatus(id, change);
      return;
    } catch (const StoreFull&) {
    }
  }
  pending_[id].status = change;
}

void JobStore::setSlurmJob(const std::string& id, const std::optional<std::string>& slurm_job) {
  std::lock_guard lock(mutex_);
  Statement s(db_, "UPDATE jobs SET slurm_job = ? WHERE id = ?");
  s.bind(1, slurm_job);
  s.bind(2, id);
  s.step();
}

void JobStore::setProgress(const std::string& id, const JobProgress& p) {
  std::lock_guard lock(mutex_);
  flushPending();
  const auto waiting = pending_.find(id);
  if (waiting == pending_.end()) {
    try {
      writeProgress(id, p);
      return;
    } catch (const StoreFull&) {
    }
  }
  pending_[id].progress = p;
}

void JobStore::writeStatus(const std::string& id, const StatusChange& change) {
  Statement s(db_,
              "UPDATE jobs SET status = ?, error = ?, "
              "started_at = CASE WHEN ? AND started_at IS NULL THEN ? ELSE started_at END, "
              "finished_at = CASE WHEN ? THEN ? WHEN ? THEN NULL ELSE finished_at END WHERE id = ?");
  s.bind(1, std::string(statusName(change.status)));
  s.bind(2, change.error);
  s.bind(3, long{change.status == JobStatus::Running});
  s.bind(4, change.at);
  s.bind(5, long{isFinished(change.status)});
  s.bind(6, change.at);
  s.bind(7, long{change.status == JobStatus::Queued});
  s.bind(8, id);
  s.step();
}

void JobStore::writeProgress(const std::string& id, const JobProgress& p) {
  Statement s(db_,
              "UPDATE jobs SET phase = ?, progress = ?, time = ?, density = ?, loose_density = ?, mean_cn = ?, "
              "records = ? WHERE id = ?");
  s.bind(1, p.phase);
  s.bind(2, p.fraction);
  s.bind(3, p.time);
  s.bind(4, p.density);
  s.bind(5, p.loose_density);
  s.bind(6, p.mean_cn);
  s.bind(7, p.records);
  s.bind(8, id);
  s.step();
}

void JobStore::flushPending() {
  while (!pending_.empty()) {
    auto it = pending_.begin();
    try {
      if (it->second.progress) {
        writeProgress(it->first, *it->second.progress);
        it->second.progress.reset();
      }
      if (it->second.status) {
        writeStatus(it->first, *it->second.status);
        it->second.status.reset();
      }
    } catch (const StoreFull&) {
      return;
    }
    pending_.erase(it);
  }
}

std::size_t JobStore::retryPending() {
  std::lock_guard lock(mutex_);
  flushPending();
  return pending_.size();
}

std::size_t JobStore::pending() {
  std::lock_guard lock(mutex_);
  return pending_.size();
}

void JobStore::overlay(JobRecord& record) const {
  const auto it = pending_.find(record.id);
  if (it == pending_.end()) return;
  if (const auto& change = it->second.status) {
    record.status = change->status;
    record.error = change->error;
    if (change->status == JobStatus::Running && !record.started_at) record.started_at = change->at;
    if (isFinished(change->status)) record.finished_at = change->at;
    if (change->status == JobStatus::Queued) record.finished_at.reset();
  }
  if (it->second.progress) record.progress = *it->second.progress;
}

}  // namespace cubepack::server
