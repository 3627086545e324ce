#pragma once
// A progress record as the progress stream sends it: the row of series.csv with its 0-based index "seq",
// non-finite numbers (an empty sampling region) as null.
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "cubepack/vibrated_packing.hpp"

namespace cubepack::server {

[[nodiscard]] nlohmann::json progressRecordJson(const ProgressRecord& record, long seq);

/// Every row of a job's series.csv as stream records; none when the file does not exist.
[[nodiscard]] std::vector<nlohmann::json> seriesRecordsJson(const std::filesystem::path& series_csv);

}  // namespace cubepack::server
