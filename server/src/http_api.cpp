#include "cubepack/server/http_api.hpp"

#include <httplib.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>

#include "cubepack/jobs/default_job.hpp"
#include "cubepack/jobs/job_config.hpp"
#include "cubepack/jobs/result_files.hpp"
#include "cubepack/server/content_type.hpp"
#include "cubepack/server/file_download.hpp"
#include "cubepack/server/job_id.hpp"
#include "cubepack/server/job_object_json.hpp"
#include "cubepack/server/openapi_document.hpp"
#include "cubepack/server/progress_record_json.hpp"
#include "cubepack/server/progress_stream.hpp"
#include "cubepack/server/utc_time.hpp"
#include "cubepack/server/request_guard.hpp"
#include "json_response.hpp"
#include "limited_http_server.hpp"

namespace cubepack::server {

namespace {

using httplib::Request;
using httplib::Response;
using nlohmann::json;

std::string reasonFor(int status) {
  switch (status) {
    case 400: return "bad request";
    case 401: return "a bearer token is required: Authorization: Bearer <token>";
    case 404: return "not found";
    case 403: return "forbidden";
    case 405: return "method not allowed";
    case 408: return "the request took too long";
    case 413: return "the request body is too large";
    case 414: return "the request URI is too long";
    case 416: return "the range is outside the file";
    case 431: return "the request headers are too large";
    case 500: return "internal error";
    case 503: return "the server is busy";
    case 507: return "the server's disk is full";
    default: return "HTTP status " + std::to_string(status);
  }
}

/// Comparison that takes as long for a near miss as for a far one, so the token cannot be guessed by timing.
bool sameSecret(const std::string& a, const std::string& b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i % (b.empty() ? 1 : b.size())]);
  return diff == 0;
}

void sendStaticFile(Response& res, const std::filesystem::path& path) {
  std::error_code ec;
  std::string body;
  std::ifstream in;
  if (std::filesystem::is_regular_file(path, ec)) in.open(path, std::ios::binary);
  if (!in.is_open() || !in) return sendError(res, 404, "no such file");
  body.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (in.bad()) return sendError(res, 404, "no such file");
  res.status = 200;
  res.set_content(body, contentType(path.filename().string()));
}

/// A job that cannot be submitted: 400 with the first error, and all of them in validate's order.
void sendJobErrors(Response& res, const std::vector<ConfigError>& errors) {
  json list = json::array();
  for (const auto& e : errors) list.push_back({{"field", e.field}, {"error", e.message}});
  sendJson(res, 400, {{"error", errors.front().message}, {"field", errors.front().field}, {"errors", list}});
}

}  // namespace

void HttpApi::install(httplib::Server& server) {
  server.set_payload_max_length(settings_.limits.max_body_bytes);
  server.set_read_timeout(5, 0);
  server.set_write_timeout(5, 0);
  server.set_keep_alive_max_count(100);
  installGuards(server);

  for (const ApiRoute& route : apiRoutes()) {
    const auto found = handlers().find(route.operation_id);
    if (found == handlers().end())
      throw std::logic_error("the route " + route.method + " " + route.path + " (" + route.operation_id +
                             ") has no handler");
    const Handler handler = found->second;
    const auto names = pathParameterNames(route.path);
    httplib::Server::Handler call = [this, handler, names](const Request& req, Response& res) {
      PathParams params;
      for (std::size_t i = 0; i < names.size() && i + 1 < req.matches.size(); ++i)
        params.add(names[i], req.matches[i + 1]);
      (this->*handler)(req, res, params);
    };
    const std::string pattern = pathRegex(route.path);
    if (route.method == "GET") server.Get(pattern, call);
    else if (route.method == "POST") server.Post(pattern, call);
    else if (route.method == "DELETE") server.Delete(pattern, call);
    else if (route.method == "PUT") server.Put(pattern, call);
    else throw std::logic_error("the route table has a method the router does not know: " + route.method);
  }
  installPage(server);
}

void HttpApi::installGuards(httplib::Server& server) {
  auto guard = std::make_shared<RequestGuard>(settings_.allowed_hosts, settings_.allowed_origins);
  server.set_pre_routing_handler([this, guard](const Request& req, Response& res) {
    // A refusal comes before the body is read: the connection closes after it, so that the unread body is
    // not taken for the next request.
    auto refuse = [&](const Refusal& refusal) {
      if (req.has_header("Content-Length") || req.has_header("Transfer-Encoding")) {
        LimitedHttpServer::closeAfterResponse();
        res.set_header("Connection", "close");
      }
      sendError(res, refusal.status, refusal.message, refusal.field);
      log_.write("refused", {{"method", req.method}, {"path", req.path.substr(0, 200)}, {"status", refusal.status},
                             {"field", refusal.field}, {"remote", req.remote_addr}});
      return httplib::Server::HandlerResponse::Handled;
    };
    if (auto refusal = guard->checkHost(req.get_header_value("Host"))) return refuse(*refusal);
    const std::string origin = req.get_header_value("Origin");
    if (req.method == "OPTIONS" && !origin.empty()) {
      // A CORS preflight: answered for the origins the server was told to allow, refused for any other.
      if (!guard->allowsOrigin(origin))
        return refuse({403,
                       "cross-origin requests are refused: Origin " + origin.substr(0, 100) +
                           " is not allowed (start the server with --allow-origin " + origin.substr(0, 100) +
                           " to allow its page)",
                       "Origin"});
      res.status = 204;
      res.set_header("Access-Control-Allow-Origin", origin);
      res.set_header("Access-Control-Allow-Methods", "GET, POST, DELETE");
      res.set_header("Access-Control-Allow-Headers", "Authorization, Content-Type, Last-Event-ID");
      res.set_header("Access-Control-Max-Age", "600");
      res.set_header("Vary", "Origin");
      return httplib::Server::HandlerResponse::Handled;
    }
    const bool changes_state =
        req.method == "POST" || req.method == "PUT" || req.method == "PATCH" || req.method == "DELETE";
    if (changes_state)
      if (auto refusal = guard->checkOrigin(origin, req.get_header_value("Host"))) return refuse(*refusal);

    // The API is /api and what lies under /api/; a page file such as /api_client.js is not.
    const bool api = req.path == "/api" || req.path.rfind("/api/", 0) == 0;
    if (settings_.token && api && req.path != "/api/health") {
      const std::string header = req.get_header_value("Authorization");
      constexpr std::string_view kBearer = "Bearer ";
      if (!(header.size() > kBearer.size() && header.compare(0, kBearer.size(), kBearer) == 0 &&
            sameSecret(header.substr(kBearer.size()), *settings_.token))) {
        res.set_header("WWW-Authenticate", "Bearer");
        return refuse({401, reasonFor(401), "Authorization"});
      }
    }
    const bool has_body = req.has_header("Transfer-Encoding") ||
                          (req.has_header("Content-Length") && req.get_header_value("Content-Length") != "0");
    if (api && changes_state && has_body)
      if (auto refusal = guard->checkContentType(req.get_header_value("Content-Type"))) return refuse(*refusal);
    return httplib::Server::HandlerResponse::Unhandled;
  });

  // Pages of the allowed origins may read the answers.
  server.set_post_routing_handler([guard](const Request& req, Response& res) {
    const std::string origin = req.get_header_value("Origin");
    if (!origin.empty() && guard->allowsOrigin(origin)) {
      res.set_header("Access-Control-Allow-Origin", origin);
      res.set_header("Vary", "Origin");
    }
  });

  // Every error gets a JSON body; a known path asked with another method is a 405 that lists the right ones.
  server.set_error_handler(httplib::Server::HandlerWithResponse([this](const Request& req, Response& res) {
    // httplib answers an unrouted request 404 (GET) or 400 (other methods); tell those apart from a bad request.
    const bool unrouted = res.body.empty() && (res.status == 404 || (res.status == 400 && !req.path.empty() &&
                                                                     req.path[0] == '/' && !req.version.empty()));
    if (unrouted) {
      const auto methods = methodsFor(req.path);
      const bool served = std::find(methods.begin(), methods.end(), req.method) != methods.end() ||
                          (req.method == "HEAD" && std::find(methods.begin(), methods.end(), "GET") != methods.end());
      if (!methods.empty() && !served) {
        std::string allow;
        for (const auto& m : methods) allow += (allow.empty() ? "" : ", ") + m;
        res.set_header("Allow", allow);
        sendError(res, 405, req.method + " is not served on " + req.path + " (allowed: " + allow + ")");
        return httplib::Server::HandlerResponse::Handled;
      }
      if (methods.empty()) {
        sendError(res, 404, "no such resource: " + req.method + " " + req.path.substr(0, 200));
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
    std::string message = reasonFor(res.status);
    if (res.status == 413)
      message += ": this server's limit is " + std::to_string(settings_.limits.max_body_bytes) + " bytes (--max-body)";
    sendError(res, res.status, message);
    return httplib::Server::HandlerResponse::Handled;
  }));

  server.set_exception_handler([this](const Request& req, Response& res, std::exception_ptr error) {
    std::string what = "unknown";
    try {
      if (error) std::rethrow_exception(error);
    } catch (const StoreFull& e) {
      log_.write("error", {{"method", req.method}, {"path", req.path}, {"error", e.what()}});
      return sendError(res, 507, std::string("the server's disk is full, so nothing was changed (") + e.what() +
                                     "); try again once space is freed");
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    log_.write("error", {{"method", req.method}, {"path", req.path}, {"error", what}});
    sendError(res, 500, "internal error: " + what);
  });

  server.set_logger([this](const Request& req, const Response& res) {
    log_.write("request", {{"method", req.method},
                           {"path", req.path},
                           {"status", res.status},
                           {"bytes", res.body.size()},
                           {"remote", req.remote_addr}});
  });
}

void HttpApi::installPage(httplib::Server& server) {
  // The static page: index.html, plain files directly in the web folder, and uPlot's dist files.
  server.Get("/", [this](const Request&, Response& res) { sendStaticFile(res, settings_.web_dir / "index.html"); });
  server.Get(R"(/([A-Za-z0-9_][A-Za-z0-9._-]*))", [this](const Request& req, Response& res) {
    sendStaticFile(res, settings_.web_dir / std::string(req.matches[1]));
  });
  server.Get(R"(/vendor/([A-Za-z0-9_][A-Za-z0-9._-]*))", [this](const Request& req, Response& res) {
    sendStaticFile(res, settings_.web_dir / "node_modules" / "uplot" / "dist" / std::string(req.matches[1]));
  });
}

std::optional<JobRecord> HttpApi::findJob(const PathParams& params, Response& res) {
  const std::string& id = params["id"];
  std::optional<JobRecord> job;
  if (isJobId(id)) job = store_.find(id);
  if (!job) sendError(res, 404, "no job " + id.substr(0, 64), "id");
  return job;
}

void HttpApi::getHealth(const Request&, Response& res, const PathParams&) {
  sendJson(res, 200, {{"status", "ok"},
                      {"version", std::string(cubepackVersion())},
                      {"queue_length", queue_.queued()},
                      {"running", queue_.running()},
                      {"workers", queue_.workers()},
                      {"connections", settings_.connections ? settings_.connections->open() : 0},
                      {"unsaved_changes", store_.pending()}});
}

void HttpApi::getOpenApi(const Request&, Response& res, const PathParams&) { sendJson(res, 200, openApiDocument()); }

void HttpApi::listJobs(const Request&, Response& res, const PathParams&) {
  json jobs = json::array();
  for (const JobRecord& job : store_.all())
    jobs.push_back(jobObjectJson(job, settings_.jobs_dir / job.id, queue_.liveProgress(job.id)));
  sendJson(res, 200, {{"jobs", jobs}});
}

void HttpApi::submitJob(const Request& req, Response& res, const PathParams&) {
  const Submission submission = checkSubmission(req.body, settings_.limits);
  if (!submission.ok()) return sendJobErrors(res, submission.errors);
  JobRecord job;
  job.id = newJobId();
  job.name = submission.config.name;
  job.job_json = submission.document.dump();
  job.created_at = utcNow();
  const auto submitted = queue_.submit(job);
  if (submitted == JobQueue::SubmitResult::Unavailable)
    return sendError(res, 503, queue_.unavailable().value_or("the executor cannot take jobs now") +
                                   "; the job was not queued, try again later");
  if (submitted == JobQueue::SubmitResult::QueueFull)
    return sendError(res, 503, "the queue is full (" + std::to_string(queue_.queued()) +
                                   " jobs waiting; --max-queued); try again later");
  const auto stored = store_.find(job.id);
  res.set_header("Location", "/api/jobs/" + job.id);
  sendJson(res, 201, jobObjectJson(stored ? *stored : job, settings_.jobs_dir / job.id));
}

void HttpApi::getDefaults(const Request&, Response& res, const PathParams&) { sendJson(res, 200, toJson(defaultJob())); }

void HttpApi::estimateJob(const Request& req, Response& res, const PathParams&) {
  const Submission submission = parseSubmission(req.body);
  if (!submission.ok()) return sendJobErrors(res, submission.errors);
  const PackingJobConfig& job = submission.config.packing();
  const JobAssessment assessment = assessJob(job, settings_.limits);
  // The throughput is measured on the job's shape only when the job is small enough to have been weighed whole.
  const double rate = assessment.cost ? throughput_.of(job) : 0;
  sendJson(res, 200, jobEstimateJson(submission.config, assessment, rate));
}

void HttpApi::getJob(const Request&, Response& res, const PathParams& params) {
  if (const auto job = findJob(params, res))
    sendJson(res, 200, jobObjectJson(*job, settings_.jobs_dir / job->id, queue_.liveProgress(job->id)));
}

void HttpApi::cancelJob(const Request&, Response& res, const PathParams& params) {
  const auto job = findJob(params, res);
  if (!job) return;
  switch (queue_.cancel(job->id)) {
    case JobQueue::CancelResult::Unknown: return sendError(res, 404, "no job " + job->id, "id");
    case JobQueue::CancelResult::Finished:
      return sendError(res, 409, "the job has already finished (" + std::string(statusName(job->status)) + ")");
    case JobQueue::CancelResult::Cancelled:
    case JobQueue::CancelResult::Stopping: break;
  }
  const auto now = store_.find(job->id);
  sendJson(res, 202, jobObjectJson(now ? *now : *job, settings_.jobs_dir / job->id, queue_.liveProgress(job->id)));
}

void HttpApi::resumeJob(const Request&, Response& res, const PathParams& params) {
  const auto job = findJob(params, res);
  if (!job) return;
  switch (queue_.resume(job->id)) {
    case JobQueue::ResumeResult::Unknown: return sendError(res, 404, "no job " + job->id, "id");
    case JobQueue::ResumeResult::Done: return sendError(res, 409, "the job is done: there is nothing to resume");
    case JobQueue::ResumeResult::NotStopped:
      return sendError(res, 409, "the job is " + std::string(statusName(job->status)) + ": only a failed or cancelled "
                                 "job can be resumed");
    case JobQueue::ResumeResult::QueueFull:
      return sendError(res, 503, "the queue is full (--max-queued); try again later");
    case JobQueue::ResumeResult::Queued: break;
  }
  const auto now = store_.find(job->id);
  sendJson(res, 202, jobObjectJson(now ? *now : *job, settings_.jobs_dir / job->id));
}

void HttpApi::streamProgress(const Request& req, Response& res, const PathParams& params) {
  const auto job = findJob(params, res);
  if (!job) return;
  std::string bad;
  const auto request = parseProgressRequest(req, bad);
  if (!request) return sendError(res, 400, bad + " must be a record number (an integer >= 0)", bad);
  if (auto channel = hub_.find(job->id)) return streamLiveProgress(res, std::move(channel), *request);
  // The job has ended (or never ran): its records are all in series.csv.
  const auto records = seriesRecordsJson(settings_.jobs_dir / job->id / result_file::kSeries);
  const auto now = store_.find(job->id);
  std::optional<std::string> end;
  if (now && isFinished(now->status)) end = statusName(now->status);
  sendRecordedProgress(res, records, *request, end);
}

void HttpApi::listFiles(const Request&, Response& res, const PathParams& params) {
  if (const auto job = findJob(params, res))
    sendJson(res, 200, {{"files", jobFilesJson(job->id, settings_.jobs_dir / job->id)}});
}

void HttpApi::getFile(const Request& req, Response& res, const PathParams& params) {
  const auto job = findJob(params, res);
  if (!job) return;
  const std::string& name = params["name"];
  if (!result_file::isServed(name)) return sendError(res, 404, "no result file is named " + name.substr(0, 64), "name");
  if (!sendFileDownload(req, res, settings_.jobs_dir / job->id / name, name))
    sendError(res, 404, "the job has no " + name + " (yet)", "name");
}

const std::map<std::string, HttpApi::Handler, std::less<>>& HttpApi::handlers() {
  static const std::map<std::string, HttpApi::Handler, std::less<>> table = {
      {"getHealth", &HttpApi::getHealth},   {"getOpenApi", &HttpApi::getOpenApi},
      {"listJobs", &HttpApi::listJobs},     {"submitJob", &HttpApi::submitJob},
      {"getDefaults", &HttpApi::getDefaults}, {"estimateJob", &HttpApi::estimateJob},
      {"getJob", &HttpApi::getJob},         {"cancelJob", &HttpApi::cancelJob},
      {"resumeJob", &HttpApi::resumeJob},   {"streamProgress", &HttpApi::streamProgress}, {"listFiles", &HttpApi::listFiles},
      {"getFile", &HttpApi::getFile},
      {"listStudies", &HttpApi::listStudies},   {"submitStudy", &HttpApi::submitStudy},
      {"getStudy", &HttpApi::getStudy},         {"cancelStudy", &HttpApi::cancelStudy},
      {"streamStudyProgress", &HttpApi::streamStudyProgress}, {"listStudyFiles", &HttpApi::listStudyFiles},
      {"getStudyFile", &HttpApi::getStudyFile},
  };
  return table;
}

}  // namespace cubepack::server
