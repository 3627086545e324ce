// The HTTP handlers of the study routes (api_routes.cpp): thin, as the job handlers are; the study service
// does the work.
#include "cubepack/server/file_download.hpp"
#include "cubepack/server/http_api.hpp"
#include "cubepack/server/job_id.hpp"
#include "cubepack/server/progress_stream.hpp"
#include "json_response.hpp"

// After the headers that bring in Eigen: httplib.h brings in <resolv.h>, whose _res macro breaks Eigen's code.
#include <httplib.h>

namespace cubepack::server {

using httplib::Request;
using httplib::Response;
using nlohmann::json;

std::optional<json> HttpApi::findStudy(const PathParams& params, Response& res) {
  const std::string& id = params["id"];
  std::optional<json> study;
  if (isJobId(id)) study = studies_.studyJson(id);
  if (!study) sendError(res, 404, "no study " + id.substr(0, 64), "id");
  return study;
}

void HttpApi::listStudies(const Request&, Response& res, const PathParams&) {
  sendJson(res, 200, {{"studies", studies_.listJson()}});
}

void HttpApi::submitStudy(const Request& req, Response& res, const PathParams&) {
  StudyLimits limits;
  limits.max_members = settings_.max_study_members;
  limits.job = settings_.limits;
  const auto submitted = studies_.submit(req.body, limits);
  if (!submitted.errors.empty()) {
    json errors = json::array();
    for (const auto& e : submitted.errors) errors.push_back({{"field", e.field}, {"error", e.message}});
    return sendJson(res, 400, {{"error", submitted.errors.front().message},
                               {"field", submitted.errors.front().field},
                               {"errors", errors}});
  }
  if (submitted.unavailable) return sendError(res, 503, *submitted.unavailable + "; nothing was queued, try again later");
  if (submitted.queue_full)
    return sendError(res, 503, "the queue has no room for the study's jobs (" + std::to_string(queue_.queued()) +
                                   " jobs waiting; --max-queued); try again later");
  const std::string& id = submitted.study->id;
  res.set_header("Location", "/api/studies/" + id);
  sendJson(res, 201, studies_.studyJson(id).value_or(json::object()));
}

void HttpApi::getStudy(const Request&, Response& res, const PathParams& params) {
  if (auto study = findStudy(params, res)) sendJson(res, 200, *study);
}

void HttpApi::cancelStudy(const Request&, Response& res, const PathParams& params) {
  const auto study = findStudy(params, res);
  if (!study) return;
  const std::string id = (*study)["id"];
  switch (studies_.cancel(id)) {
    case StudyService::CancelResult::Unknown: return sendError(res, 404, "no study " + id, "id");
    case StudyService::CancelResult::Finished:
      return sendError(res, 409, "the study has already ended (" + (*study)["status"].get<std::string>() + ")");
    case StudyService::CancelResult::Cancelled: break;
  }
  sendJson(res, 202, studies_.studyJson(id).value_or(*study));
}

void HttpApi::streamStudyProgress(const Request& req, Response& res, const PathParams& params) {
  const auto study = findStudy(params, res);
  if (!study) return;
  const std::string id = (*study)["id"];
  std::string bad;
  const auto request = parseProgressRequest(req, bad);
  if (!request) return sendError(res, 400, bad + " must be a record number (an integer >= 0)", bad);
  if (auto channel = studies_.channel(id)) return streamLiveProgress(res, std::move(channel), *request);
  sendRecordedProgress(res, studies_.records(id), *request, studies_.endStatus(id));
}

void HttpApi::listStudyFiles(const Request&, Response& res, const PathParams& params) {
  if (const auto study = findStudy(params, res)) sendJson(res, 200, {{"files", (*study)["files"]}});
}

void HttpApi::getStudyFile(const Request& req, Response& res, const PathParams& params) {
  const auto study = findStudy(params, res);
  if (!study) return;
  const std::string& name = params["file"];
  if (!StudyService::isStudyFileName(name))
    return sendError(res, 404, "no study file is named " + name.substr(0, 64), "file");
  if (!sendFileDownload(req, res, studies_.folder((*study)["id"]) / name, name))
    sendError(res, 404, "the study has no " + name + " (yet)", "file");
}

}  // namespace cubepack::server
