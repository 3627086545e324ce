#pragma once
// Structured log lines: one JSON object per line on a stream (stderr by the serve command), with "time" and
// "event" first, so that `jq` or a log collector reads them without parsing prose.
#include <cstdio>
#include <mutex>
#include <string>

#include <nlohmann/json.hpp>

namespace cubepack::server {

class ServerLog {
 public:
  explicit ServerLog(std::FILE* out) : out_(out) {}

  /// Write {"time": now, "event": event, ...fields} and flush it; safe from any thread.
  void write(const std::string& event, const nlohmann::json& fields = nlohmann::json::object());

 private:
  std::FILE* out_;
  std::mutex mutex_;
};

}  // namespace cubepack::server
