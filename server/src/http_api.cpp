#include "cubepack/server/http_api.hpp"

#include <httplib.h>

#include <chrono>
#include <fstream>
#include <memory>

#include "cubepack/jobs/job_config.hpp"
#include "cubepack/server/api_routes.hpp"
#include "cubepack/server/job_id.hpp"
#include "cubepack/server/job_object_json.hpp"
#include "cubepack/server/openapi_document.hpp"
#include "cubepack/server/progress_record_json.hpp"
#include "cubepack/jobs/result_files.hpp"
#include "cubepack/server/content_type.hpp"
#include "cubepack/server/utc_time.hpp"

namespace cubepack::server {

namespace {

using httplib::Request;
using httplib::Response;
using nlohmann::json;

// Files up to this size are sent from memory; larger ones are streamed from disk.
constexpr std::size_t kInMemoryFileLimit = 1 << 20;
// How long a progress stream waits for a record before it looks whether its watcher is still there.
constexpr auto kStreamPoll = std::chrono::milliseconds(1000);
// Longest silence on an SSE stream before a comment line is sent.
constexpr auto kHeartbeat = std::chrono::seconds(15);
// Threads serving connections: each open progress stream holds one.
constexpr std::size_t kConnectionThreads = 64;

void sendJson(Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(body.dump(-1, ' ', false, json::error_handler_t::replace) + "\n", kJsonType);
}

void sendError(Response& res, int status, const std::string& message, const std::string& field = "") {
  json body = {{"error", message}};
  if (!field.empty()) body["field"] = field;
  sendJson(res, status, body);
}

std::string reasonFor(int status) {
  switch (status) {
    case 400: return "bad request";
    case 401: return "a bearer token is required: Authorization: Bearer <token>";
    case 404: return "not found";
    case 405: return "method not allowed";
    case 408: return "the request took too long";
    case 413: return "the request body is too large";
    case 414: return "the request URI is too long";
    case 416: return "the range is outside the file";
    case 431: return "the request headers are too large";
    case 500: return "internal error";
    case 503: return "the server is busy";
    default: return "HTTP status " + std::to_string(status);
  }
}

/// Comparison that takes as long for a near miss as for a far one, so the token cannot be guessed by timing.
bool sameSecret(const std::string& a, const std::string& b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i % (b.empty() ? 1 : b.size())]);
  return diff == 0;
}

bool readWholeFile(const std::filesystem::path& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return !in.bad();
}

void sendStaticFile(Response& res, const std::filesystem::path& path) {
  std::error_code ec;
  std::string body;
  if (!std::filesystem::is_regular_file(path, ec) || !readWholeFile(path, body))
    return sendError(res, 404, "no such file");
  res.status = 200;
  res.set_content(body, contentType(path.filename().string()));
}

/// A non-negative integer from a header or parameter, or nullopt when it is not one.
std::optional<long> parseCount(const std::string& text) {
  if (text.empty() || text.size() > 18) return std::nullopt;
  long value = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    value = value * 10 + (c - '0');
  }
  return value;
}

/// One progress record in the stream's framing.
std::string frame(const std::string& record, long seq, bool sse) {
  if (!sse) return record + "\n";
  return "id: " + std::to_string(seq) + "\nevent: progress\ndata: " + record + "\n\n";
}

std::string endFrame(const std::string& status) {
  return "event: end\ndata: " + json{{"status", status}}.dump() + "\n\n";
}

}  // namespace

void HttpApi::install(httplib::Server& server) {
  server.new_task_queue = [] { return new httplib::ThreadPool(kConnectionThreads); };
  server.set_payload_max_length(settings_.limits.max_body_bytes);
  server.set_read_timeout(5, 0);
  server.set_write_timeout(5, 0);

  server.set_pre_routing_handler([this](const Request& req, Response& res) {
    // The API is /api and what lies under /api/; a page file such as /api_client.js is not.
    const bool api = req.path == "/api" || req.path.rfind("/api/", 0) == 0;
    if (!settings_.token || !api || req.path == "/api/health")
      return httplib::Server::HandlerResponse::Unhandled;
    const std::string header = req.get_header_value("Authorization");
    constexpr std::string_view kBearer = "Bearer ";
    if (header.size() > kBearer.size() && header.compare(0, kBearer.size(), kBearer) == 0 &&
        sameSecret(header.substr(kBearer.size()), *settings_.token))
      return httplib::Server::HandlerResponse::Unhandled;
    res.set_header("WWW-Authenticate", "Bearer");
    sendError(res, 401, reasonFor(401));
    return httplib::Server::HandlerResponse::Handled;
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

  server.Get("/api/health", [this](const Request&, Response& res) {
    sendJson(res, 200, {{"status", "ok"},
                        {"version", std::string(cubepackVersion())},
                        {"queue_length", queue_.queued()},
                        {"running", queue_.running()},
                        {"workers", queue_.workers()}});
  });

  server.Get("/api/openapi.json", [](const Request&, Response& res) { sendJson(res, 200, openApiDocument()); });

  server.Get("/api/jobs", [this](const Request&, Response& res) {
    json jobs = json::array();
    for (const JobRecord& job : store_.all())
      jobs.push_back(jobObjectJson(job, settings_.jobs_dir / job.id, queue_.liveProgress(job.id)));
    sendJson(res, 200, {{"jobs", jobs}});
  });

  server.Post("/api/jobs", [this](const Request& req, Response& res) {
    const Submission submission = checkSubmission(req.body, settings_.limits);
    if (!submission.ok()) {
      json errors = json::array();
      for (const auto& e : submission.errors) errors.push_back({{"field", e.field}, {"error", e.message}});
      return sendJson(res, 400, {{"error", submission.errors.front().message},
                                 {"field", submission.errors.front().field},
                                 {"errors", errors}});
    }
    JobRecord job;
    job.id = newJobId();
    job.name = submission.config.name;
    job.job_json = submission.document.dump();
    job.created_at = utcNow();
    if (queue_.submit(job) == JobQueue::SubmitResult::QueueFull)
      return sendError(res, 503, "the queue is full (" + std::to_string(queue_.queued()) +
                                     " jobs waiting; --max-queued); try again later");
    const auto stored = store_.find(job.id);
    res.set_header("Location", "/api/jobs/" + job.id);
    sendJson(res, 201, jobObjectJson(stored ? *stored : job, settings_.jobs_dir / job.id));
  });

  // The job of the request's first path parameter, or a 404 already sent.
  auto findJob = [this](const Request& req, Response& res) -> std::optional<JobRecord> {
    const std::string id = req.matches[1];
    std::optional<JobRecord> job;
    if (isJobId(id)) job = store_.find(id);
    if (!job) sendError(res, 404, "no job " + id.substr(0, 64), "id");
    return job;
  };

  server.Get(R"(/api/jobs/([^/]+))", [this, findJob](const Request& req, Response& res) {
    if (const auto job = findJob(req, res))
      sendJson(res, 200, jobObjectJson(*job, settings_.jobs_dir / job->id, queue_.liveProgress(job->id)));
  });

  server.Delete(R"(/api/jobs/([^/]+))", [this, findJob](const Request& req, Response& res) {
    const auto job = findJob(req, res);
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
  });

  server.Get(R"(/api/jobs/([^/]+)/progress)", [this, findJob](const Request& req, Response& res) {
    const auto job = findJob(req, res);
    if (!job) return;
    const bool sse = req.get_header_value("Accept").find("text/event-stream") != std::string::npos;
    // Resume after a record: the SSE reconnect header, or ?after=n for clients that cannot set headers.
    long next = 0;
    std::optional<std::pair<std::string, std::string>> after;
    if (req.has_header("Last-Event-ID")) after = {"Last-Event-ID", req.get_header_value("Last-Event-ID")};
    else if (req.has_param("after")) after = {"after", req.get_param_value("after")};
    if (after) {
      const auto seq = parseCount(after->second);
      if (!seq) return sendError(res, 400, after->first + " must be a record number (an integer >= 0)", after->first);
      next = *seq + 1;
    }
    const std::string type = sse ? "text/event-stream" : "application/x-ndjson";
    res.set_header("Cache-Control", "no-cache");
    res.set_header("X-Accel-Buffering", "no");

    if (auto channel = hub_.find(job->id)) {
      struct Watch {
        std::shared_ptr<ProgressChannel> channel;
        long next;
        std::chrono::steady_clock::time_point last_write;
      };
      auto watch = std::make_shared<Watch>(Watch{std::move(channel), next, std::chrono::steady_clock::now()});
      res.status = 200;
      res.set_chunked_content_provider(type, [watch, sse](std::size_t, httplib::DataSink& sink) {
        const auto batch = watch->channel->waitFrom(static_cast<std::size_t>(watch->next), kStreamPoll);
        const auto now = std::chrono::steady_clock::now();
        std::string out;
        for (const auto& record : batch.records) out += frame(record, watch->next++, sse);
        if (batch.closed) {
          if (sse && batch.end_status) out += endFrame(*batch.end_status);
          if (!out.empty() && !sink.write(out.data(), out.size())) return false;
          sink.done();
          return true;
        }
        if (!out.empty()) {
          watch->last_write = now;
          return sink.write(out.data(), out.size());
        }
        // Nothing new. An SSE comment now and then finds a watcher that has gone (the write fails) while a
        // job waits in the queue, and keeps proxies from timing the stream out; NDJSON has no comments.
        if (sse && now - watch->last_write >= kHeartbeat) {
          watch->last_write = now;
          static constexpr char kComment[] = ": waiting\n\n";
          return sink.write(kComment, sizeof kComment - 1);
        }
        return sink.is_writable();
      });
      return;
    }
    // The job has ended (or never ran): its records are all in series.csv.
    const auto records = seriesRecordsJson(settings_.jobs_dir / job->id / result_file::kSeries);
    std::string body;
    for (long seq = next; seq < static_cast<long>(records.size()); ++seq) body += frame(records[seq].dump(), seq, sse);
    const auto now = store_.find(job->id);
    if (sse && now && isFinished(now->status)) body += endFrame(statusName(now->status));
    res.status = 200;
    res.set_content(body, type);
  });

  server.Get(R"(/api/jobs/([^/]+)/files/)", [this, findJob](const Request& req, Response& res) {
    if (const auto job = findJob(req, res))
      sendJson(res, 200, {{"files", jobFilesJson(job->id, settings_.jobs_dir / job->id)}});
  });

  server.Get(R"(/api/jobs/([^/]+)/files/([^/]+))", [this, findJob](const Request& req, Response& res) {
    const auto job = findJob(req, res);
    if (!job) return;
    const std::string name = req.matches[2];
    if (!result_file::isServed(name)) return sendError(res, 404, "no result file is named " + name.substr(0, 64), "name");
    const std::string type = contentType(name);
    const auto path = settings_.jobs_dir / job->id / name;
    std::error_code ec;
    const auto size = std::filesystem::is_regular_file(path, ec) ? std::filesystem::file_size(path, ec) : 0;
    if (ec || !std::filesystem::is_regular_file(path, ec))
      return sendError(res, 404, "the job has no " + name + " (yet)", "name");
    if (req.get_param_value("inline") != "1")
      res.set_header("Content-Disposition", "attachment; filename=\"" + name + "\"");
    res.set_header("Accept-Ranges", "bytes");
    // The status stays unset: httplib makes it 206 for a Range request and cuts the body to the range.
    if (size <= kInMemoryFileLimit) {
      std::string body;
      if (!readWholeFile(path, body)) return sendError(res, 404, "the job has no " + name + " (yet)", "name");
      res.set_content(body, type);
      return;
    }
    auto file = std::make_shared<std::ifstream>(path, std::ios::binary);
    res.set_content_provider(size, type, [file](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
      char buffer[64 * 1024];
      file->clear();
      file->seekg(static_cast<std::streamoff>(offset));
      while (length > 0) {
        const std::size_t chunk = std::min(length, sizeof buffer);
        file->read(buffer, static_cast<std::streamsize>(chunk));
        const auto got = static_cast<std::size_t>(file->gcount());
        if (got == 0 || !sink.write(buffer, got)) return false;
        length -= got;
      }
      return true;
    });
  });

  // The static page: index.html, plain files directly in the web folder, and uPlot's dist files.
  server.Get("/", [this](const Request&, Response& res) { sendStaticFile(res, settings_.web_dir / "index.html"); });
  server.Get(R"(/([A-Za-z0-9_][A-Za-z0-9._-]*))", [this](const Request& req, Response& res) {
    sendStaticFile(res, settings_.web_dir / std::string(req.matches[1]));
  });
  server.Get(R"(/vendor/([A-Za-z0-9_][A-Za-z0-9._-]*))", [this](const Request& req, Response& res) {
    sendStaticFile(res, settings_.web_dir / "node_modules" / "uplot" / "dist" / std::string(req.matches[1]));
  });
}

}  // namespace cubepack::server
