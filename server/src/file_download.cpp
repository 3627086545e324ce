#include "cubepack/server/file_download.hpp"

#include <httplib.h>

#include <fstream>
#include <memory>

#include "cubepack/server/content_type.hpp"

namespace cubepack::server {

namespace {

// Files up to this size are sent from memory; larger ones are streamed from disk.
constexpr std::size_t kInMemoryFileLimit = 1 << 20;

bool readWholeFile(const std::filesystem::path& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return !in.bad();
}

}  // namespace

bool sendFileDownload(const httplib::Request& req, httplib::Response& res, const std::filesystem::path& path,
                      const std::string& name) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return false;
  const std::string type = contentType(name);
  std::string body;
  if (size <= kInMemoryFileLimit && !readWholeFile(path, body)) return false;
  if (req.get_param_value("inline") != "1")
    res.set_header("Content-Disposition", "attachment; filename=\"" + name + "\"");
  res.set_header("Accept-Ranges", "bytes");
  // The status stays unset: httplib makes it 206 for a Range request and cuts the body to the range.
  if (size <= kInMemoryFileLimit) {
    res.set_content(body, type);
    return true;
  }
  auto file = std::make_shared<std::ifstream>(path, std::ios::binary);
  res.set_content_provider(size, type, [file](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
    char buffer[64 * 1024];
    file->clear();
    file->seekg(static_cast<std::streamoff>(offset));
    while (length > 0) {
      const std::size_t chunk = std::min(length, sizeof buffer);
      file->read(buffer, static_cast<std::streamsize>(chunk));
      const auto got = static_cast<std::size_t>(file->gcount());
      if (got == 0 || !sink.write(buffer, got)) return false;
      length -= got;
    }
    return true;
  });
  return true;
}

}  // namespace cubepack::server
