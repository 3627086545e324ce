#pragma once
// The files of a job folder the API serves: only these names, so a request can never name another path.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cubepack::server {

/// The content type of result file `name`, or nullopt when `name` is not a result file (job.json, series.csv,
/// summary.json, result.h5, the render outputs and packing_NNNN.vtu snapshots).
[[nodiscard]] std::optional<std::string> resultFileType(std::string_view name);

/// The fixed names, in the order the job object lists them (snapshots follow them).
[[nodiscard]] const std::vector<std::string>& resultFileNames();

}  // namespace cubepack::server
