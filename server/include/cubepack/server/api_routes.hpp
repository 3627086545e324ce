#pragma once
// The API's operations as one table. Each row names a method, an OpenAPI path template, the operation's id
// and its OpenAPI description; the HTTP layer registers one handler per row (found by the operation id) and
// answers 405 from it, and the OpenAPI document is made from it. A new resource family (e.g. studies) is
// new rows and their handlers.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace cubepack::server {

struct ApiRoute {
  std::string method;        ///< "GET", "POST", "DELETE"
  std::string path;          ///< OpenAPI template, e.g. "/api/jobs/{id}"; each {name} is one path segment
  std::string operation_id;  ///< e.g. "getJob": names the handler and the OpenAPI operationId
  nlohmann::json operation;  ///< the OpenAPI operation object but operationId (summary, responses, ...)
};

[[nodiscard]] const std::vector<ApiRoute>& apiRoutes();

/// The methods the API serves on a concrete path (e.g. "/api/jobs/3f2b...") — empty when no route has it.
[[nodiscard]] std::vector<std::string> methodsFor(std::string_view path);

/// The names of a template's {parameters}, in order: {"id", "name"} for "/api/jobs/{id}/files/{name}".
[[nodiscard]] std::vector<std::string> pathParameterNames(std::string_view path_template);

/// The regular expression of a template for the router: literal text escaped, each {name} one segment.
[[nodiscard]] std::string pathRegex(std::string_view path_template);

/// A request's path parameters by name.
class PathParams {
 public:
  void add(std::string name, std::string value) { values_.emplace_back(std::move(name), std::move(value)); }
  /// The value of {name}; empty when the route has no such parameter.
  [[nodiscard]] const std::string& operator[](std::string_view name) const;

 private:
  std::vector<std::pair<std::string, std::string>> values_;
};

}  // namespace cubepack::server
