#include "cubepack/server/job_object_json.hpp"

#include <algorithm>
#include <fstream>

#include "cubepack/jobs/result_files.hpp"

namespace cubepack::server {

namespace {

template <class T>
nlohmann::json orNull(const std::optional<T>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

nlohmann::json studyPartJson(const std::optional<StudyPart>& part) {
  if (!part) return nullptr;
  nlohmann::json out = {{"id", part->study_id},
                        {"role", part->isPour() ? "pour" : "member"},
                        {"name", part->name},
                        {"url", "/api/studies/" + part->study_id}};
  if (!part->isPour()) out["member"] = part->member;
  return out;
}

}  // namespace

nlohmann::json readJsonFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return nullptr;
  const auto parsed = nlohmann::json::parse(in, nullptr, false);
  return parsed.is_discarded() ? nlohmann::json(nullptr) : parsed;
}

nlohmann::json jobFilesJson(const std::string& id, const std::filesystem::path& folder) {
  nlohmann::json files = nlohmann::json::array();
  auto add = [&](const std::string& name) {
    std::error_code ec;
    const auto path = folder / name;
    if (!std::filesystem::is_regular_file(path, ec)) return;
    const auto size = std::filesystem::file_size(path, ec);
    if (ec) return;
    files.push_back({{"name", name}, {"size", size}, {"url", "/api/jobs/" + id + "/files/" + name}});
  };
  const auto& fixed = result_file::servedNames();
  for (const auto& name : fixed) add(name);
  std::error_code ec;
  std::vector<std::string> snapshots;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (result_file::isServed(name) && std::find(fixed.begin(), fixed.end(), name) == fixed.end())
      snapshots.push_back(name);
  }
  std::sort(snapshots.begin(), snapshots.end());
  for (const auto& name : snapshots) add(name);
  return files;
}

nlohmann::json jobObjectJson(const JobRecord& job, const std::filesystem::path& folder,
                             const std::optional<JobProgress>& live) {
  const JobProgress& p = live ? *live : job.progress;
  const std::string self = "/api/jobs/" + job.id;
  const auto document = nlohmann::json::parse(job.job_json, nullptr, false);
  nlohmann::json summary = nullptr;
  if (job.status == JobStatus::Done) summary = readJsonFile(folder / result_file::kSummary);
  return {{"id", job.id},
          {"name", job.name},
          {"status", statusName(job.status)},
          {"phase", orNull(p.phase)},
          {"progress", job.status == JobStatus::Done ? 1.0 : p.fraction},
          {"time", p.time},
          {"density", orNull(p.density)},
          {"loose_density", orNull(p.loose_density)},
          {"mean_cn", orNull(p.mean_cn)},
          {"created_at", job.created_at},
          {"started_at", orNull(job.started_at)},
          {"finished_at", orNull(job.finished_at)},
          {"error", orNull(job.error)},
          {"job", document.is_discarded() ? nlohmann::json(nullptr) : document},
          {"summary", summary},
          {"files", jobFilesJson(job.id, folder)},
          {"study", studyPartJson(job.study)},
          {"slurm_job", orNull(job.slurm_job)},
          {"links", {{"self", self}, {"progress", self + "/progress"}, {"files", self + "/files/"}}}};
}

}  // namespace cubepack::server
