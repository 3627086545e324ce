#include "cubepack/server/run_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <ifaddrs.h>
#include <sys/file.h>
#include <netinet/in.h>
#include <unistd.h>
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
#include "cubepack/server/slurm_executor.hpp"
#include "limited_http_server.hpp"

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

/// An address as a Host header gives it: IPv6 in brackets.
std::string asHostName(const std::string& address) {
  return address.find(':') != std::string::npos && address.front() != '[' ? "[" + address + "]" : address;
}

/// The names a Host header may give besides loopback: those of --allow-host, the address listened on, and
/// when that is every address (0.0.0.0 or ::), the machine's name and the addresses of its interfaces.
std::vector<std::string> hostNames(const ServeOptions& options) {
  std::vector<std::string> names = options.allow_hosts;
  if (isLoopback(options.host)) return names;
  if (options.host != "0.0.0.0" && options.host != "::" && options.host != "[::]") {
    names.push_back(asHostName(options.host));
    return names;
  }
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) == 0 && name[0]) names.emplace_back(name);
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) == 0) {
    for (const ifaddrs* a = list; a; a = a->ifa_next) {
      if (!a->ifa_addr) continue;
      char text[INET6_ADDRSTRLEN] = {};
      if (a->ifa_addr->sa_family == AF_INET)
        inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(a->ifa_addr)->sin_addr, text, sizeof text);
      else if (a->ifa_addr->sa_family == AF_INET6)
        inet_ntop(AF_INET6, &reinterpret_cast<const sockaddr_in6*>(a->ifa_addr)->sin6_addr, text, sizeof text);
      if (text[0]) names.push_back(asHostName(text));
    }
    freeifaddrs(list);
  }
  return names;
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
    const bool on_slurm = options.executor == "slurm";
    if (on_slurm && options.shared_dir.empty()) {
      log.write("refused", {{"error", "--executor slurm needs --shared-dir: a folder the server and the nodes both see"}});
      return kExitBadInput;
    }
    // On Slurm the jobs' folders are where the nodes write them.
    const auto jobs_dir = on_slurm ? std::filesystem::absolute(options.shared_dir) / "jobs" : options.data / "jobs";
    std::filesystem::create_directories(options.data);
    std::filesystem::create_directories(jobs_dir);
    // One server per data folder: a second one would run the same queued jobs. The lock goes with the
    // process, however it ends.
    const auto lock_path = options.data / "lock";
    const int lock = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (lock < 0 || ::flock(lock, LOCK_EX | LOCK_NB) != 0) {
      log.write("refused", {{"data", options.data.string()},
                            {"error", "another cubepack serve is using the data folder " + options.data.string() +
                                          " (" + lock_path.string() + " is locked)"}});
      if (lock >= 0) ::close(lock);
      return kExitFailure;
    }
    JobStore store(options.data / "jobs.db");
    ProgressHub hub;
    std::unique_ptr<SlurmExecutor> slurm;
    if (on_slurm) {
      SlurmExecutorSettings slurm_settings;
      slurm_settings.jobs_dir = jobs_dir;
      slurm_settings.scripts_dir = std::filesystem::absolute(options.shared_dir) / "slurm";
      slurm_settings.batch = options.slurm;
      if (slurm_settings.batch.cubepack.empty()) slurm_settings.batch.cubepack = std::filesystem::read_symlink("/proc/self/exe");
      slurm_settings.poll = std::chrono::milliseconds(static_cast<long>(options.slurm_poll * 1000));
      slurm_settings.array_at_once = options.workers;
      slurm = std::make_unique<SlurmExecutor>(store, hub, log, slurm_settings);
    }
    JobQueueSettings queue_settings{jobs_dir, options.workers, cores, options.max_queued, {}, slurm.get()};
    StudyService* study_news = nullptr;  // set below: the queue tells the study service of its jobs' changes
    queue_settings.on_change = [&study_news](const std::string& id) {
      if (study_news) study_news->jobChanged(id);
    };
    JobQueue queue(store, hub, log, queue_settings);
    StudyService studies(store, queue, hub, log, StudyServiceSettings{options.data / "studies", jobs_dir});
    studies.start();
    study_news = &studies;
    const Recovery recovery = queue.start();
    log.write("recovered", {{"queued", recovery.queued},
                            {"resumed", recovery.resumed},
                            {"restarted", recovery.restarted},
                            {"attached", recovery.attached},
                            {"data", options.data.string()}});

    LimitedHttpServer http(options.connections);
    HttpApiSettings settings;
    settings.jobs_dir = jobs_dir;
    settings.web_dir = options.web;
    settings.token = options.token;
    settings.limits = options.limits;
    settings.max_study_members = options.max_study_members;
    settings.allowed_hosts = hostNames(options);
    settings.allowed_origins = options.allow_origins;
    settings.connections = &http.connections();
    HttpApi api(store, queue, hub, studies, log, settings);
    api.install(http);
    int port = options.port;
    if (port == 0) port = http.bind_to_any_port(options.host);
    else if (!http.bind_to_port(options.host, port)) port = -1;
    http.widenBacklog(static_cast<int>(std::min<std::size_t>(options.connections.max_connections, 4096)));
    if (port <= 0) {
      log.write("error", {{"error", "cannot listen on " + options.host + ":" + std::to_string(options.port)}});
      queue.shutdown();
      return kExitFailure;
    }
    log.write("listening", {{"host", options.host},
                            {"port", port},
                            {"workers", queue.workers()},
                            {"executor", options.executor},
                            {"threads_per_job", queue.threadsFor(0)},
                            {"token", options.token.has_value()},
                            {"allowed_hosts", settings.allowed_hosts},
                            {"allowed_origins", settings.allowed_origins},
                            {"max_connections", options.connections.max_connections},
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
