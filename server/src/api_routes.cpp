#include "cubepack/server/api_routes.hpp"

#include "cubepack/server/job_estimate.hpp"
#include "cubepack/server/openapi_document.hpp"

namespace cubepack::server {

namespace {

using nlohmann::json;
using openapi::errorResponse;
using openapi::jsonResponse;
using openapi::ref;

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

json objectOf(const char* property, const json& schema) {
  return {{"type", "object"}, {"properties", {{property, schema}}}};
}

/// A progress stream's operation: its records from the first (or after the one named), then live until the end.
json progressOperation(const char* summary, const char* record_schema, const char* end_says, const json& not_found,
                       const json& unauthorized) {
  return {{"summary", summary},
          {"parameters",
           json::array({{{"name", "after"},
                         {"in", "query"},
                         {"required", false},
                         {"schema", {{"type", "integer"}}},
                         {"description", "resume after this seq (as the Last-Event-ID header)"}},
                        {{"name", "Last-Event-ID"}, {"in", "header"}, {"required", false}, {"schema", {{"type", "integer"}}}}})},
          {"responses",
           {{"200",
             {{"description",
               std::string("NDJSON (one record per line), or Server-Sent Events (event: progress, id: seq; then event: "
                           "end with ") + end_says + ") for Accept: text/event-stream"},
              {"content",
               {{"application/x-ndjson", {{"schema", ref(record_schema)}}},
                {"text/event-stream", {{"schema", {{"type", "string"}}}}}}}}},
            {"400", errorResponse("after or Last-Event-ID is not an integer")},
            {"401", unauthorized},
            {"404", not_found}}}};
}

/// A file download's operation (Range requests answered with 206).
json downloadOperation(const char* summary, const char* not_found, const json& unauthorized) {
  return {{"summary", summary},
          {"parameters",
           json::array({{{"name", "inline"},
                         {"in", "query"},
                         {"required", false},
                         {"schema", {{"type", "integer"}, {"enum", {1}}}},
                         {"description", "1: no Content-Disposition attachment"}}})},
          {"responses",
           {{"200", {{"description", "the file"}}},
            {"206", {{"description", "the requested byte range"}}},
            {"401", unauthorized},
            {"404", errorResponse(not_found)},
            {"416", errorResponse("the range is outside the file")}}}};
}

/// A folder listing's operation: the files that exist.
json filesOperation(const char* summary, const json& not_found, const json& unauthorized) {
  return {{"summary", summary},
          {"responses",
           {{"200", jsonResponse("the files", objectOf("files", {{"type", "array"}, {"items", ref("File")}}))},
            {"401", unauthorized},
            {"404", not_found}}}};
}

std::vector<ApiRoute> makeRoutes() {
  const json unauthorized = errorResponse("bearer token missing or wrong (when the server has one)");
  const json not_found = errorResponse("no such job");
  const json no_study = errorResponse("no such study");
  const json health = {{"type", "object"},
                       {"properties",
                        {{"status", {{"type", "string"}}},
                         {"version", {{"type", "string"}}},
                         {"queue_length", {{"type", "integer"}}},
                         {"running", {{"type", "integer"}}},
                         {"workers", {{"type", "integer"}}},
                         {"connections", {{"type", "integer"}, {"description", "connections open now"}}},
                         {"unsaved_changes",
                          {{"type", "integer"},
                           {"description", "job changes waiting for disk space to be written to jobs.db"}}}}}};
  return {
      {"GET", "/api/health", "getHealth",
       {{"summary", "liveness, version and queue length (no token needed)"},
        {"security", json::array()},
        {"responses", {{"200", jsonResponse("the server is up", health)}}}}},
      {"GET", "/api/openapi.json", "getOpenApi",
       {{"summary", "this document"},
        {"responses", {{"200", {{"description", "the OpenAPI document"}}}, {"401", unauthorized}}}}},
      {"GET", "/api/defaults", "getDefaults",
       {{"summary",
         "the default job (examples/default.json, the job `make run` runs, built in) with every default written "
         "out, as `cubepack validate` prints it: what a submit form starts from"},
        {"responses", {{"200", jsonResponse("the filled-in default job", {{"type", "object"}})}, {"401", unauthorized}}}}},
      {"GET", "/api/jobs", "listJobs",
       {{"summary", "every job, newest first"},
        {"responses",
         {{"200", jsonResponse("the jobs", objectOf("jobs", {{"type", "array"}, {"items", ref("Job")}}))},
          {"401", unauthorized}}}}},
      {"POST", "/api/jobs", "submitJob",
       {{"summary", "submit a vibrated-packing job (the job JSON `cubepack run` reads)"},
        {"requestBody", {{"required", true}, {"content", {{"application/json", {{"schema", {{"type", "object"}}}}}}}}},
        {"responses",
         {{"201", jsonResponse("queued; Location names the job", ref("Job"))},
          {"400", errorResponse("the job is invalid: the same fields and messages as cubepack validate")},
          {"401", unauthorized},
          {"413", errorResponse("the body is larger than the server's limit")},
          {"503", errorResponse("the queue is full")},
          {"507", errorResponse("the server's disk is full: the job was not stored")}}}}},
      {"POST", "/api/jobs/estimate", "estimateJob",
       {{"summary",
         "what a job would cost, and whether this server's limits would take it, without submitting it: the same "
         "body and validation as POST /api/jobs; nothing is stored"},
        {"requestBody", {{"required", true}, {"content", {{"application/json", {{"schema", {{"type", "object"}}}}}}}}},
        {"responses",
         {{"200", jsonResponse("the estimate; accepted is false when a limit would refuse the job", jobEstimateSchema())},
          {"400", errorResponse("the job is invalid: the same fields and messages as cubepack validate")},
          {"401", unauthorized},
          {"413", errorResponse("the body is larger than the server's limit")}}}}},
      {"GET", "/api/jobs/{id}", "getJob",
       {{"summary", "a job: status, progress, summary when done, files"},
        {"responses", {{"200", jsonResponse("the job", ref("Job"))}, {"401", unauthorized}, {"404", not_found}}}}},
      {"DELETE", "/api/jobs/{id}", "cancelJob",
       {{"summary", "cancel a queued job at once, a running one at its next progress record"},
        {"responses",
         {{"202", jsonResponse("cancelled or stopping", ref("Job"))},
          {"401", unauthorized},
          {"404", not_found},
          {"409", errorResponse("the job has already finished")}}}}},
      {"POST", "/api/jobs/{id}/resume", "resumeJob",
       {{"summary",
         "queue a failed or cancelled job again (e.g. after its disk was full): it goes on from its last "
         "checkpoint to the same result as a run without a break, or starts over when it has none; no body"},
        {"responses",
         {{"202", jsonResponse("queued again", ref("Job"))},
          {"401", unauthorized},
          {"404", not_found},
          {"409", errorResponse("the job is queued, running or done")},
          {"503", errorResponse("the queue is full")},
          {"507", errorResponse("the server's disk is full")}}}}},
      {"GET", "/api/jobs/{id}/progress", "streamProgress",
       progressOperation("every progress record from the first, then live until the job ends", "ProgressRecord",
                         "the status", not_found, unauthorized)},
      {"GET", "/api/jobs/{id}/files/", "listFiles",
       filesOperation("the job's result files that exist", not_found, unauthorized)},
      {"GET", "/api/jobs/{id}/files/{name}", "getFile",
       downloadOperation("a result file; Range requests answered with 206", "no such job, or no such file", unauthorized)},
      {"GET", "/api/studies", "listStudies",
       {{"summary", "every study, newest first"},
        {"responses",
         {{"200", jsonResponse("the studies", objectOf("studies", {{"type", "array"}, {"items", ref("Study")}}))},
          {"401", unauthorized}}}}},
      {"POST", "/api/studies", "submitStudy",
       {{"summary",
         "submit a study (the study JSON `cubepack study` reads: a base job, the fields it varies and their values, "
         "the seeds); its shared pours and its members are queued as jobs"},
        {"requestBody", {{"required", true}, {"content", {{"application/json", {{"schema", {{"type", "object"}}}}}}}}},
        {"responses",
         {{"201", jsonResponse("queued; Location names the study", ref("Study"))},
          {"400", errorResponse("the study is invalid: every bad field with its path, as cubepack study says it")},
          {"401", unauthorized},
          {"413", errorResponse("the body is larger than the server's limit")},
          {"503", errorResponse("the queue has no room for the study's jobs")},
          {"507", errorResponse("the server's disk is full: the study was not stored")}}}}},
      {"GET", "/api/studies/{id}", "getStudy",
       {{"summary", "a study: status, its members and pours (as jobs), the summary over seeds, its files"},
        {"responses",
         {{"200", jsonResponse("the study", ref("Study"))}, {"401", unauthorized}, {"404", no_study}}}}},
      {"DELETE", "/api/studies/{id}", "cancelStudy",
       {{"summary", "cancel the study: its queued jobs at once, its running ones within a time step"},
        {"responses",
         {{"202", jsonResponse("cancelled or stopping", ref("Study"))},
          {"401", unauthorized},
          {"404", no_study},
          {"409", errorResponse("the study has already ended")}}}}},
      {"GET", "/api/studies/{id}/progress", "streamStudyProgress",
       progressOperation("the study's records from the first, then live until it ends: one per pour or member state "
                         "change (a member's result with its done record), and a last one (kind study) with the RLP "
                         "and RCP estimates",
                         "StudyRecord", "the study's status", no_study, unauthorized)},
      {"GET", "/api/studies/{id}/files/", "listStudyFiles",
       filesOperation("the study's files that exist: study.json, the tables and, once it has ended, its pictures",
                      no_study, unauthorized)},
      {"GET", "/api/studies/{id}/files/{file}", "getStudyFile",
       downloadOperation("a file of the study; Range requests answered with 206", "no such study, or no such file",
                         unauthorized)},
  };
}

}  // namespace

const std::vector<ApiRoute>& apiRoutes() {
  static const std::vector<ApiRoute> routes = makeRoutes();
  return routes;
}

std::vector<std::string> methodsFor(std::string_view path) {
  std::vector<std::string> methods;
  for (const auto& route : apiRoutes())
    if (fits(route.path, path)) methods.push_back(route.method);
  return methods;
}

std::vector<std::string> pathParameterNames(std::string_view path_template) {
  std::vector<std::string> names;
  for (std::size_t open = path_template.find('{'); open != std::string_view::npos;
       open = path_template.find('{', open + 1)) {
    const auto close = path_template.find('}', open);
    if (close == std::string_view::npos) break;
    names.emplace_back(path_template.substr(open + 1, close - open - 1));
  }
  return names;
}

std::string pathRegex(std::string_view path_template) {
  std::string out;
  for (std::size_t i = 0; i < path_template.size(); ++i) {
    const char c = path_template[i];
    if (c == '{') {
      const auto close = path_template.find('}', i);
      if (close == std::string_view::npos) break;
      out += "([^/]+)";
      i = close;
    } else {
      if (std::string_view(".^$|()[]*+?\\").find(c) != std::string_view::npos) out += '\\';
      out += c;
    }
  }
  return out;
}

const std::string& PathParams::operator[](std::string_view name) const {
  static const std::string none;
  for (const auto& [key, value] : values_)
    if (key == name) return value;
  return none;
}

}  // namespace cubepack::server
