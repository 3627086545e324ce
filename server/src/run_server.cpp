#include "cubepack/server/run_server.hpp"

#include <arpa/inet.h>
#include <httplib.h>
#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <cstdlib>
#include <thread>

#include "cubepack/jobs/exit_code.hpp"
#include "cubepack/jobs/job_config.hpp"
#include "cubepack/server/http_api.hpp"
#include "cubepack/server/job_queue.hpp"
#include "cubepack/server/job_store.hpp"
#include "cubepack/server/progress_hub.hpp"
#include "cubepack/server/server_log.hpp"

#ifndef CUBEPACK_WEB_DIR
#define CUBEPACK_WEB_DIR "web"
#endif

namespace cubepack::server {

namespace {

bool isLoopback(const std::string& host) {
  if (host == "localhost" || host == "::1") return true;
  in_addr address{};
  return inet_pton(AF_INET, host.c_str(), &address) == 1 && (ntohl(address.s_addr) >> 24) == 127;
}

}  // namespace

int runServer(ServeOptions options) {
  ServerLog log(stderr);
  if (!options.token) {
    if (const char* env = std::getenv("CUBEPACK_TOKEN"); env && *env) options.token = env;
  }
  if (options.token && options.token->empty()) options.token.reset();
  if (!isLoopback(options.host) && !options.token) {
    log.write("refused", {{"host", options.host},
                          {"error", "listening on " + options.host +
                                        " (not loopback) needs a bearer token: give --token or set CUBEPACK_TOKEN"}});
    return kExitBadInput;
  }
  if (options.web.empty()) options.web = CUBEPACK_WEB_DIR;
  const int cores = options.cores > 0 ? options.cores : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  // Signals are taken by one thread with sigwait, so no handler runs inside the engine or a request.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  signal(SIGPIPE, SIG_IGN);  // a watcher that hangs up is a failed write, not the end of the server

  try {
    const auto jobs_dir = options.data / "jobs";
    std::filesystem::create_directories(jobs_dir);
    JobStore store(options.data / "jobs.db");
    ProgressHub hub;
    JobQueue queue(store, hub, log,
                   JobQueueSettings{jobs_dir, options.workers, cores, options.max_queued});
    const Recovery recovery = queue.start();
    log.write("recovered", {{"queued", recovery.queued},
                            {"resumed", recovery.resumed},
                            {"restarted", recovery.restarted},
                            {"data", options.data.string()}});

    httplib::Server http;
    HttpApi api(store, queue, hub, log, HttpApiSettings{jobs_dir, options.web, options.token, options.limits});
    api.install(http);
    int port = options.port;
    if (port == 0) port = http.bind_to_any_port(options.host);
    else if (!http.bind_to_port(options.host, port)) port = -1;
    if (port <= 0) {
      log.write("error", {{"error", "cannot listen on " + options.host + ":" + std::to_string(options.port)}});
      queue.shutdown();
      return kExitFailure;
    }
    log.write("listening", {{"host", options.host},
                            {"port", port},
                            {"workers", queue.workers()},
                            {"threads_per_job", queue.threadsFor(0)},
                            {"token", options.token.has_value()},
                            {"version", std::string(cubepackVersion())}});

    std::atomic<bool> signalled{false};
    std::thread stopper([&] {
      int signal_number = 0;
      sigwait(&stop_signals, &signal_number);
      signalled = true;
      log.write("stopping", {{"signal", signal_number == SIGTERM ? "SIGTERM" : "SIGINT"},
                             {"running", queue.running()}});
      queue.shutdown();  // running jobs checkpoint; the API still answers meanwhile
      hub.closeAll();
      http.stop();
    });
    if (!http.listen_after_bind()) log.write("error", {{"error", "the listener stopped unexpectedly"}});
    if (!signalled) pthread_kill(stopper.native_handle(), SIGTERM);  // the listener failed: stop the rest
    stopper.join();
    log.write("stopped", {{"queue_length", queue.queued()}});
    return kExitOk;
  } catch (const std::exception& e) {
    log.write("error", {{"error", e.what()}});
    return kExitFailure;
  }
}

}  // namespace cubepack::server
