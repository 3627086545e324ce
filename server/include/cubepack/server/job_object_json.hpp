#pragma once
// A job as the API shows it (the "job object" of docs/architecture.md's server API): its record, live
// progress when running, summary.json when done, the result files that exist, and links.
#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "cubepack/server/job_record.hpp"

namespace cubepack::server {

/// `folder` is the job's DATA/jobs/<id>/; `live` overrides the stored progress of a running job.
[[nodiscard]] nlohmann::json jobObjectJson(const JobRecord& job, const std::filesystem::path& folder,
                                           const std::optional<JobProgress>& live = std::nullopt);

/// A JSON file's content (a job's or a study's summary.json), or null when it is missing or does not parse.
[[nodiscard]] nlohmann::json readJsonFile(const std::filesystem::path& path);

/// The result files of a job folder that exist: [{"name", "size", "url"}, ...].
[[nodiscard]] nlohmann::json jobFilesJson(const std::string& id, const std::filesystem::path& folder);

}  // namespace cubepack::server
