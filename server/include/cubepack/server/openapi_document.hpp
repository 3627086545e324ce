#pragma once
// The OpenAPI 3 description of the API, served at /api/openapi.json. Its operations are those of apiRoutes();
// a test checks both ways.
#include <nlohmann/json.hpp>

namespace cubepack::server {

[[nodiscard]] nlohmann::json openApiDocument();

}  // namespace cubepack::server
