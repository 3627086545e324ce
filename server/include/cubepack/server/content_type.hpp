#pragma once
// The content type of a file the server sends, by its extension: one table for the page's files and the
// jobs' result files.
#include <string>
#include <string_view>

namespace cubepack::server {

inline constexpr const char* kJsonType = "application/json; charset=utf-8";

/// E.g. "image/png" for "packing.png"; application/octet-stream for an extension not in the table.
[[nodiscard]] std::string contentType(std::string_view file_name);

}  // namespace cubepack::server
