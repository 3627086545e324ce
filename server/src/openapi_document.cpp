#include "cubepack/server/openapi_document.hpp"

#include "cubepack/jobs/job_config.hpp"

namespace cubepack::server {

namespace {

using nlohmann::json;

json ref(const char* name) { return {{"$ref", std::string("#/components/schemas/") + name}}; }

json jsonResponse(const char* description, const json& schema) {
  return {{"description", description}, {"content", {{"application/json", {{"schema", schema}}}}}};
}

json errorResponse(const char* description) { return jsonResponse(description, ref("Error")); }

json idParameter() {
  return {{"name", "id"}, {"in", "path"}, {"required", true}, {"schema", {{"type", "string"}, {"format", "uuid"}}}};
}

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

}  // namespace

json openApiDocument() {
  const json unauthorized = errorResponse("bearer token missing or wrong (when the server has one)");
  const json not_found = errorResponse("no such job");
  json paths;
  paths["/api/health"]["get"] = {
      {"summary", "liveness, version and queue length (no token needed)"},
      {"security", json::array()},
      {"responses",
       {{"200", jsonResponse("the server is up",
                             {{"type", "object"},
                              {"properties", {{"status", {{"type", "string"}}}, {"version", {{"type", "string"}}},
                                              {"queue_length", {{"type", "integer"}}}, {"running", {{"type", "integer"}}},
                                              {"workers", {{"type", "integer"}}}}}})}}}};
  paths["/api/openapi.json"]["get"] = {{"summary", "this document"},
                                       {"responses", {{"200", {{"description", "the OpenAPI document"}}},
                                                      {"401", unauthorized}}}};
  paths["/api/jobs"]["get"] = {
      {"summary", "every job, newest first"},
      {"responses", {{"200", jsonResponse("the jobs", {{"type", "object"},
                                                       {"properties", {{"jobs", {{"type", "array"}, {"items", ref("Job")}}}}}})},
                     {"401", unauthorized}}}};
  paths["/api/jobs"]["post"] = {
      {"summary", "submit a vibrated-packing job (the job JSON `cubepack run` reads)"},
      {"requestBody", {{"required", true}, {"content", {{"application/json", {{"schema", {{"type", "object"}}}}}}}}},
      {"responses",
       {{"201", jsonResponse("queued; Location names the job", ref("Job"))},
        {"400", errorResponse("the job is invalid: the same fields and messages as cubepack validate")},
        {"401", unauthorized},
        {"413", errorResponse("the body is larger than the server's limit")},
        {"503", errorResponse("the queue is full")}}}};
  paths["/api/jobs/{id}"]["parameters"] = json::array({idParameter()});
  paths["/api/jobs/{id}"]["get"] = {
      {"summary", "a job: status, progress, summary when done, files"},
      {"responses", {{"200", jsonResponse("the job", ref("Job"))}, {"401", unauthorized}, {"404", not_found}}}};
  paths["/api/jobs/{id}"]["delete"] = {
      {"summary", "cancel a queued job at once, a running one at its next progress record"},
      {"responses", {{"202", jsonResponse("cancelled or stopping", ref("Job"))},
                     {"401", unauthorized},
                     {"404", not_found},
                     {"409", errorResponse("the job has already finished")}}}};
  paths["/api/jobs/{id}/progress"]["parameters"] = json::array(
      {idParameter(),
       {{"name", "after"}, {"in", "query"}, {"required", false}, {"schema", {{"type", "integer"}}},
        {"description", "resume after this seq (as the Last-Event-ID header)"}},
       {{"name", "Last-Event-ID"}, {"in", "header"}, {"required", false}, {"schema", {{"type", "integer"}}}}});
  paths["/api/jobs/{id}/progress"]["get"] = {
      {"summary", "every progress record from the first, then live until the job ends"},
      {"responses",
       {{"200", {{"description", "NDJSON (one record per line), or Server-Sent Events (event: progress, id: seq; "
                                 "then event: end with the status) for Accept: text/event-stream"},
                 {"content", {{"application/x-ndjson", {{"schema", ref("ProgressRecord")}}},
                              {"text/event-stream", {{"schema", {{"type", "string"}}}}}}}}},
        {"400", errorResponse("after or Last-Event-ID is not an integer")},
        {"401", unauthorized},
        {"404", not_found}}}};
  paths["/api/jobs/{id}/files/"]["parameters"] = json::array({idParameter()});
  paths["/api/jobs/{id}/files/"]["get"] = {
      {"summary", "the job's result files that exist"},
      {"responses", {{"200", jsonResponse("the files", {{"type", "object"},
                                                        {"properties", {{"files", {{"type", "array"}, {"items", ref("File")}}}}}})},
                     {"401", unauthorized},
                     {"404", not_found}}}};
  paths["/api/jobs/{id}/files/{name}"]["parameters"] = json::array(
      {idParameter(),
       {{"name", "name"}, {"in", "path"}, {"required", true},
        {"schema", {{"type", "string"},
                    {"pattern", "^(job\\.json|series\\.csv|summary\\.json|result\\.h5|packing\\.vtu|packing\\.pvd|"
                                "packing\\.png|packing_orientation\\.png|packing_cn\\.png|density\\.png|"
                                "packing_[0-9]{4}\\.vtu)$"}}}},
       {{"name", "inline"}, {"in", "query"}, {"required", false}, {"schema", {{"type", "integer"}, {"enum", {1}}}},
        {"description", "1: no Content-Disposition attachment"}}});
  paths["/api/jobs/{id}/files/{name}"]["get"] = {
      {"summary", "a result file; Range requests answered with 206"},
      {"responses", {{"200", {{"description", "the file"}}},
                     {"206", {{"description", "the requested byte range"}}},
                     {"401", unauthorized},
                     {"404", errorResponse("no such job, or no such file")},
                     {"416", errorResponse("the range is outside the file")}}}};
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
