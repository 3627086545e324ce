#pragma once
// The HTTP side of the server: the /api routes of the route table (api_routes.hpp), the bearer token check,
// JSON errors for every 4xx/5xx, one log line per request, and the static page. Handlers are thin: they turn
// requests into calls on the store, the queue and the hub, and their results into JSON.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cubepack/jobs/job_submission.hpp"
#include "cubepack/server/api_routes.hpp"
#include "cubepack/server/connection_registry.hpp"
#include "cubepack/server/job_estimate.hpp"
#include "cubepack/server/job_queue.hpp"
#include "cubepack/server/job_store.hpp"
#include "cubepack/server/progress_hub.hpp"
#include "cubepack/server/server_log.hpp"
#include "cubepack/server/study_service.hpp"

namespace httplib {
class Server;
struct Request;
struct Response;
}  // namespace httplib

namespace cubepack::server {

struct HttpApiSettings {
  std::filesystem::path jobs_dir;         ///< DATA/jobs
  std::filesystem::path web_dir;          ///< the static page's folder
  std::optional<std::string> token;       ///< required as "Authorization: Bearer <token>" on /api but health
  SubmissionLimits limits;
  int max_study_members = 500;            ///< members of one study (-)
  std::vector<std::string> allowed_hosts;    ///< names besides loopback that the Host header may give
  std::vector<std::string> allowed_origins;  ///< origins whose pages may use the API across origins
  const ConnectionRegistry* connections = nullptr;  ///< for the health answer
};

class HttpApi {
 public:
  HttpApi(JobStore& store, JobQueue& queue, ProgressHub& hub, StudyService& studies, ServerLog& log,
          HttpApiSettings settings)
      : store_(store), queue_(queue), hub_(hub), studies_(studies), log_(log), settings_(std::move(settings)) {}

  /// Register the routes and handlers on `server` (also its payload limit and timeouts). Throws
  /// std::logic_error when a row of the route table has no handler.
  void install(httplib::Server& server);

  using Handler = void (HttpApi::*)(const httplib::Request&, httplib::Response&, const PathParams&);

 private:
  void getHealth(const httplib::Request&, httplib::Response&, const PathParams&);
  void getOpenApi(const httplib::Request&, httplib::Response&, const PathParams&);
  void listJobs(const httplib::Request&, httplib::Response&, const PathParams&);
  void getDefaults(const httplib::Request&, httplib::Response&, const PathParams&);
  void submitJob(const httplib::Request&, httplib::Response&, const PathParams&);
  void estimateJob(const httplib::Request&, httplib::Response&, const PathParams&);
  void getJob(const httplib::Request&, httplib::Response&, const PathParams&);
  void cancelJob(const httplib::Request&, httplib::Response&, const PathParams&);
  void resumeJob(const httplib::Request&, httplib::Response&, const PathParams&);
  void streamProgress(const httplib::Request&, httplib::Response&, const PathParams&);
  void listFiles(const httplib::Request&, httplib::Response&, const PathParams&);
  void getFile(const httplib::Request&, httplib::Response&, const PathParams&);
  // study_handlers.cpp
  void listStudies(const httplib::Request&, httplib::Response&, const PathParams&);
  void submitStudy(const httplib::Request&, httplib::Response&, const PathParams&);
  void getStudy(const httplib::Request&, httplib::Response&, const PathParams&);
  void cancelStudy(const httplib::Request&, httplib::Response&, const PathParams&);
  void streamStudyProgress(const httplib::Request&, httplib::Response&, const PathParams&);
  void listStudyFiles(const httplib::Request&, httplib::Response&, const PathParams&);
  void getStudyFile(const httplib::Request&, httplib::Response&, const PathParams&);

  /// The handler of each operation of the route table, by operation id.
  static const std::map<std::string, Handler, std::less<>>& handlers();
  /// The job named by the path's {id}, or nullopt with a 404 sent.
  std::optional<JobRecord> findJob(const PathParams& params, httplib::Response& res);
  /// The study named by the path's {id} as the API shows it, or nullopt with a 404 sent.
  std::optional<nlohmann::json> findStudy(const PathParams& params, httplib::Response& res);
  void installGuards(httplib::Server& server);
  void installPage(httplib::Server& server);

  JobStore& store_;
  JobQueue& queue_;
  ProgressHub& hub_;
  StudyService& studies_;
  ServerLog& log_;
  HttpApiSettings settings_;
  ThroughputGauge throughput_;  ///< for the wall time of estimates
};

}  // namespace cubepack::server
