#include "cubepack/server/api_routes.hpp"

namespace cubepack::server {

namespace {

/// True when `path` fits `pattern`, where each {name} stands for one non-empty segment without '/'.
bool fits(std::string_view pattern, std::string_view path) {
  std::size_t i = 0, j = 0;
  while (i < pattern.size()) {
    if (pattern[i] == '{') {
      const auto close = pattern.find('}', i);
      if (close == std::string_view::npos) return false;
      const std::size_t start = j;
      while (j < path.size() && path[j] != '/') ++j;
      if (j == start) return false;
      i = close + 1;
    } else {
      if (j >= path.size() || path[j] != pattern[i]) return false;
      ++i;
      ++j;
    }
  }
  return j == path.size();
}

}  // namespace

const std::vector<ApiRoute>& apiRoutes() {
  static const std::vector<ApiRoute> routes = {
      {"GET", "/api/health"},
      {"GET", "/api/openapi.json"},
      {"GET", "/api/jobs"},
      {"POST", "/api/jobs"},
      {"GET", "/api/jobs/{id}"},
      {"DELETE", "/api/jobs/{id}"},
      {"GET", "/api/jobs/{id}/progress"},
      {"GET", "/api/jobs/{id}/files/"},
      {"GET", "/api/jobs/{id}/files/{name}"},
  };
  return routes;
}

std::vector<std::string> methodsFor(std::string_view path) {
  std::vector<std::string> methods;
  for (const auto& route : apiRoutes())
    if (fits(route.path, path)) methods.push_back(route.method);
  return methods;
}

}  // namespace cubepack::server
