#pragma once
// JSON answers of the HTTP layer: a body and a status, and the API's error shape {error, field}.
#include <httplib.h>

#include <string>

#include <nlohmann/json.hpp>

#include "cubepack/server/content_type.hpp"

namespace cubepack::server {

inline void sendJson(httplib::Response& res, int status, const nlohmann::json& body) {
  res.status = status;
  res.set_content(body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n", kJsonType);
}

inline void sendError(httplib::Response& res, int status, const std::string& message, const std::string& field = "") {
  nlohmann::json body = {{"error", message}};
  if (!field.empty()) body["field"] = field;
  sendJson(res, status, body);
}

}  // namespace cubepack::server
