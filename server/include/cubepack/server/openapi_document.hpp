#pragma once
// The OpenAPI 3 description of the API, served at /api/openapi.json, made from the route table (apiRoutes()):
// each row's operation, the path parameters of its template, and the shared schemas.
#include <nlohmann/json.hpp>

namespace cubepack::server {

[[nodiscard]] nlohmann::json openApiDocument();

/// Pieces of OpenAPI the route table describes its operations with.
namespace openapi {
[[nodiscard]] nlohmann::json ref(const char* schema_name);
[[nodiscard]] nlohmann::json jsonResponse(const char* description, const nlohmann::json& schema);
[[nodiscard]] nlohmann::json errorResponse(const char* description);
/// The schema of the {name} parameter of result files: a pattern made from result_file::servedNames().
[[nodiscard]] nlohmann::json resultFileNameSchema();
}  // namespace openapi

}  // namespace cubepack::server
