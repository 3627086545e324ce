#pragma once
// A result file as a download: its content type by name, an attachment unless ?inline=1, byte ranges
// (206, or 416 outside the file); small files from memory, larger ones streamed from disk.
#include <filesystem>
#include <string>

namespace httplib {
struct Request;
struct Response;
}  // namespace httplib

namespace cubepack::server {

/// Answer with the file at `path`, sent as `name`; false (nothing sent) when it is not a readable file.
[[nodiscard]] bool sendFileDownload(const httplib::Request& req, httplib::Response& res,
                                    const std::filesystem::path& path, const std::string& name);

}  // namespace cubepack::server
