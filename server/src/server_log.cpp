#include "cubepack/server/server_log.hpp"

#include "cubepack/server/utc_time.hpp"

namespace cubepack::server {

void ServerLog::write(const std::string& event, const nlohmann::json& fields) {
  // nlohmann::ordered_json keeps time and event at the front of the line, where people look first.
  nlohmann::ordered_json line;
  line["time"] = utcNow();
  line["event"] = event;
  for (const auto& [key, value] : fields.items()) line[key] = value;
  const std::string text = line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  std::lock_guard lock(mutex_);
  std::fputs(text.c_str(), out_);
  std::fflush(out_);
}

}  // namespace cubepack::server
