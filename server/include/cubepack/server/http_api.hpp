#pragma once
// The HTTP side of the server: the /api routes of docs/architecture.md ("The server's API"), the bearer
// token check, JSON errors for every 4xx/5xx, one log line per request, and the static page. Handlers are
// thin: they turn requests into calls on the store, the queue and the hub, and their results into JSON.
#include <filesystem>
#include <optional>
#include <string>

#include "cubepack/server/job_queue.hpp"
#include "cubepack/server/job_store.hpp"
#include "cubepack/jobs/job_submission.hpp"
#include "cubepack/server/progress_hub.hpp"
#include "cubepack/server/server_log.hpp"

namespace httplib {
class Server;
}

namespace cubepack::server {

struct HttpApiSettings {
  std::filesystem::path jobs_dir;         ///< DATA/jobs
  std::filesystem::path web_dir;          ///< the static page's folder
  std::optional<std::string> token;       ///< required as "Authorization: Bearer <token>" on /api but health
  SubmissionLimits limits;
};

class HttpApi {
 public:
  HttpApi(JobStore& store, JobQueue& queue, ProgressHub& hub, ServerLog& log, HttpApiSettings settings)
      : store_(store), queue_(queue), hub_(hub), log_(log), settings_(std::move(settings)) {}

  /// Register the routes and handlers on `server` (also its payload limit and timeouts).
  void install(httplib::Server& server);

 private:
  JobStore& store_;
  JobQueue& queue_;
  ProgressHub& hub_;
  ServerLog& log_;
  HttpApiSettings settings_;
};

}  // namespace cubepack::server
