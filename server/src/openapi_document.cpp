#include "cubepack/server/openapi_document.hpp"

#include <cctype>
#include <string_view>

#include "cubepack/jobs/job_config.hpp"
#include "cubepack/jobs/result_files.hpp"
#include "cubepack/server/api_routes.hpp"

namespace cubepack::server {

using nlohmann::json;

namespace {

using openapi::ref;

json schemas() {
  const json nullableNumber = {{"type", "number"}, {"nullable", true}};
  const json nullableString = {{"type", "string"}, {"nullable", true}};
  json job_object = {
      {"type", "object"},
      {"properties",
       {{"id", {{"type", "string"}, {"format", "uuid"}}},
        {"name", {{"type", "string"}}},
        {"status", {{"type", "string"}, {"enum", {"queued", "running", "done", "failed", "cancelled"}}}},
        {"phase", {{"type", "string"}, {"nullable", true}, {"enum", {"pour", "vibrate", "relax", "done", nullptr}}}},
        {"progress", {{"type", "number"}, {"minimum", 0}, {"maximum", 1},
                      {"description", "fraction of the protocol's expected simulated time"}}},
        {"time", {{"type", "number"}, {"description", "simulated time of the latest record (s)"}}},
        {"density", nullableNumber},
        {"loose_density", nullableNumber},
        {"mean_cn", nullableNumber},
        {"created_at", {{"type", "string"}, {"format", "date-time"}}},
        {"started_at", nullableString},
        {"finished_at", nullableString},
        {"error", nullableString},
        {"job", {{"type", "object"}, {"description", "the filled-in job"}}},
        {"summary", {{"type", "object"}, {"nullable", true}, {"description", "summary.json when done"}}},
        {"files", {{"type", "array"}, {"items", ref("File")}}},
        {"slurm_job", {{"type", "string"}, {"nullable", true},
                       {"description", "the Slurm job (or array task, 123_4) running it, under --executor slurm"}}},
        {"study", {{"type", "object"},
                   {"nullable", true},
                   {"description", "the study the job is part of: one of its shared pours, or one of its members"},
                   {"properties",
                    {{"id", {{"type", "string"}, {"format", "uuid"}}},
                     {"role", {{"type", "string"}, {"enum", {"pour", "member"}}}},
                     {"member", {{"type", "integer"}, {"description", "index in the study's order (members only)"}}},
                     {"name", {{"type", "string"}, {"description", "the member's name, e.g. gamma=2_seed=1, or the pour's"}}},
                     {"url", {{"type", "string"}}}}}}},
        {"links", {{"type", "object"},
                   {"properties", {{"self", {{"type", "string"}}}, {"progress", {{"type", "string"}}},
                                   {"files", {{"type", "string"}}}}}}}}}};
  const json study_job = {{"type", "object"},
                          {"properties",
                           {{"name", {{"type", "string"}}},
                            {"job", {{"type", "string"}, {"format", "uuid"}}},
                            {"status", {{"type", "string"}}},
                            {"url", {{"type", "string"}}},
                            {"member", {{"type", "integer"}}},
                            {"pour", {{"type", "string"}, {"description", "the id of the pour job it starts from"}}},
                            {"error", {{"type", "string"}}}}}};
  const json counts = {{"type", "object"},
                       {"description", "members by status, and the pours"},
                       {"properties",
                        {{"members", {{"type", "integer"}}}, {"queued", {{"type", "integer"}}},
                         {"running", {{"type", "integer"}}}, {"done", {{"type", "integer"}}},
                         {"failed", {{"type", "integer"}}}, {"cancelled", {{"type", "integer"}}},
                         {"pours", {{"type", "integer"}}}, {"pours_done", {{"type", "integer"}}}}}};
  const json study_object = {
      {"type", "object"},
      {"properties",
       {{"id", {{"type", "string"}, {"format", "uuid"}}},
        {"name", {{"type", "string"}}},
        {"status", {{"type", "string"}, {"enum", {"queued", "running", "done", "failed", "cancelled"}}}},
        {"created_at", {{"type", "string"}, {"format", "date-time"}}},
        {"cancelled_at", nullableString},
        {"study", {{"type", "object"}, {"description", "the filled-in study, as study.json holds it"}}},
        {"axes", {{"type", "array"},
                  {"description", "the varied fields in the study's order, with their values"},
                  {"items", {{"type", "object"},
                             {"properties", {{"field", {{"type", "string"}}}, {"values", {{"type", "array"}}}}}}}}},
        {"counts", counts},
        {"pours", {{"type", "array"}, {"items", study_job}}},
        {"members", {{"type", "array"}, {"items", study_job}}},
        {"summary", {{"type", "object"}, {"nullable", true},
                     {"description", "summary.json: each point's quantities over its seeds (mean, sd, n), RLP and RCP"}}},
        {"files", {{"type", "array"}, {"items", ref("File")}}},
        {"links", {{"type", "object"},
                   {"properties", {{"self", {{"type", "string"}}}, {"progress", {{"type", "string"}}},
                                   {"files", {{"type", "string"}}}}}}}}}};
  return {
      {"Error",
       {{"type", "object"},
        {"required", {"error"}},
        {"properties",
         {{"error", {{"type", "string"}}},
          {"field", {{"type", "string"}, {"description", "dotted path of the offending field"}}},
          {"errors", {{"type", "array"},
                      {"items", {{"type", "object"},
                                 {"properties", {{"field", {{"type", "string"}}}, {"error", {{"type", "string"}}}}}}}}}}}}},
      {"File",
       {{"type", "object"},
        {"properties", {{"name", {{"type", "string"}}}, {"size", {{"type", "integer"}}}, {"url", {{"type", "string"}}}}}}},
      {"Job", job_object},
      {"Study", study_object},
      {"StudyRecord",
       {{"type", "object"},
        {"properties",
         {{"seq", {{"type", "integer"}}},
          {"kind", {{"type", "string"}, {"enum", {"submitted", "pour", "member", "study"}},
                    {"description", "study: the last record, when the study has ended"}}},
          {"status", {{"type", "string"}}},
          {"name", {{"type", "string"}}},
          {"job", {{"type", "string"}, {"format", "uuid"}}},
          {"member", {{"type", "integer"}}},
          {"values", {{"type", "object"}, {"description", "the member's value of each varied field"}}},
          {"seed", {{"type", "integer"}}},
          {"result", {{"type", "object"}, {"description", "a done member's quantities, as members.csv's columns"}}},
          {"error", {{"type", "string"}}},
          {"counts", counts},
          {"rlp", {{"type", "object"}, {"nullable", true}}},
          {"rcp", {{"type", "object"}, {"nullable", true}}}}}}},
      {"ProgressRecord",
       {{"type", "object"},
        {"properties",
         {{"seq", {{"type", "integer"}}},
          {"step", {{"type", "integer"}}},
          {"time", {{"type", "number"}}},
          {"phase", {{"type", "string"}}},
          {"density", nullableNumber},
          {"density_error", nullableNumber},
          {"mean_cn", nullableNumber},
          {"kinetic_energy", {{"type", "number"}}},
          {"bed_height", {{"type", "number"}}},
          {"container_displacement", {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 3}, {"maxItems", 3}}}}}}},
  };
}

json idParameter() {
  return {{"name", "id"}, {"in", "path"}, {"required", true}, {"schema", {{"type", "string"}, {"format", "uuid"}}}};
}

/// The OpenAPI description of a path parameter of the route table.
json pathParameter(const std::string& name) {
  if (name == "id") return idParameter();
  json schema = name == "name"   ? openapi::resultFileNameSchema()
                : name == "file" ? json{{"type", "string"},
                                        {"pattern", "^(study\\.json|members\\.csv|summary\\.csv|summary\\.json|"
                                                    "[A-Za-z0-9][A-Za-z0-9._-]*\\.png)$"}}
                                 : json{{"type", "string"}};
  return {{"name", name}, {"in", "path"}, {"required", true}, {"schema", schema}};
}

std::string escapedForPattern(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (std::string_view(".^$|()[]{}*+?\\").find(c) != std::string_view::npos) out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

namespace openapi {

json ref(const char* name) { return {{"$ref", std::string("#/components/schemas/") + name}}; }

json jsonResponse(const char* description, const json& schema) {
  return {{"description", description}, {"content", {{"application/json", {{"schema", schema}}}}}};
}

json errorResponse(const char* description) { return jsonResponse(description, ref("Error")); }

json resultFileNameSchema() {
  std::string pattern = "^(";
  for (const auto& name : result_file::servedNames()) {
    pattern += escapedForPattern(name);
    pattern += '|';
  }
  // The snapshots: packing_NNNN.vtu, the digits of the index as a character class.
  std::string snapshot = escapedForPattern(result_file::snapshotName(0, "vtu"));
  snapshot.replace(snapshot.find("0000"), 4, "[0-9]{4}");
  pattern += snapshot;
  pattern += ")$";
  return {{"type", "string"}, {"pattern", pattern}};
}

}  // namespace openapi

json openApiDocument() {
  json paths = json::object();
  for (const ApiRoute& route : apiRoutes()) {
    std::string method = route.method;
    for (auto& c : method) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    json operation = route.operation;
    operation["operationId"] = route.operation_id;
    // What the guards answer on every operation (request_guard.hpp).
    json& responses = operation["responses"];
    if (!responses.contains("403"))
      responses["403"] = openapi::errorResponse(
          "Host is not a name of this server, or a state-changing request came from another site's page (Origin)");
    if (operation.contains("requestBody") && !responses.contains("415"))
      responses["415"] = openapi::errorResponse("the body is not sent as Content-Type: application/json");
    json& item = paths[route.path];
    item[method] = operation;
    const auto names = pathParameterNames(route.path);
    if (!names.empty() && !item.contains("parameters")) {
      item["parameters"] = json::array();
      for (const auto& name : names) item["parameters"].push_back(pathParameter(name));
    }
  }
  return {{"openapi", "3.0.3"},
          {"info", {{"title", "cubepack job server"},
                    {"version", std::string(cubepackVersion())},
                    {"description", "Runs vibrated-packing jobs of cubes; see docs/architecture.md."}}},
          {"paths", paths},
          {"components", {{"schemas", schemas()},
                          {"securitySchemes", {{"bearer", {{"type", "http"}, {"scheme", "bearer"}}}}}}},
          {"security", json::array({{{"bearer", json::array()}}})}};
}

}  // namespace cubepack::server
