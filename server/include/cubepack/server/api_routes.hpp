#pragma once
// The API's operations as one table: the HTTP layer answers 405 from it, the OpenAPI document is checked
// against it by a test, so the three never drift apart.
#include <string>
#include <string_view>
#include <vector>

namespace cubepack::server {

struct ApiRoute {
  std::string method;  ///< "GET", "POST", "DELETE"
  std::string path;    ///< OpenAPI template, e.g. "/api/jobs/{id}"
};

[[nodiscard]] const std::vector<ApiRoute>& apiRoutes();

/// The methods the API serves on a concrete path (e.g. "/api/jobs/3f2b...") — empty when no route has it.
[[nodiscard]] std::vector<std::string> methodsFor(std::string_view path);

}  // namespace cubepack::server
