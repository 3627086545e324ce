#pragma once
// What the server tests share: a real `cubepack serve` process on a free loopback port with its own data
// folder, started, killed and restarted, and the small jobs they submit.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <httplib.h>
#include <nlohmann/json.hpp>

namespace server_support {

namespace fs = std::filesystem;
using nlohmann::json;

/// A tiny periodic job through the whole protocol in a few seconds (100 cubes, 2 spheres per edge, 5 cycles).
inline json tinyJob() {
  return json::parse(R"({ "name": "tiny", "seed": 1, "threads": 1,
    "particle": { "shape": "cube", "side": 0.01, "spheres_per_edge": 2, "count": 100 },
    "container": { "type": "box", "width": 0.04, "depth": 0.04, "periodic_xy": true },
    "vibration": { "axis": "z", "frequency": 50, "gamma": 2, "cycles": 5 },
    "relax": { "settle_energy": 1e-6, "min_time": 0.02, "max_time": 2 } })");
}

/// A smaller job still (40 cubes, 2 cycles, ~80 records), for tests that only need some job to finish.
inline json smallJob() {
  json job = tinyJob();
  job["name"] = "small";
  job["particle"]["count"] = 40;
  job["container"]["width"] = 0.035;
  job["container"]["depth"] = 0.035;
  job["vibration"]["cycles"] = 2;
  job["output"] = {{"probe_samples", 2000}, {"progress_every", 400}};  // ~80 records, cheap to measure
  return job;
}

/// A job that runs far longer than any test waits: for cancelling while it runs.
inline json longJob() {
  json job = smallJob();
  job["name"] = "long";
  job["vibration"]["cycles"] = 5000;
  return job;
}

inline std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A fresh empty folder under the system's temporary folder.
inline fs::path freshFolder(const std::string& prefix) {
  std::random_device device;
  const fs::path dir = fs::temp_directory_path() / (prefix + "-" + std::to_string(device()) + std::to_string(device()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// One `cubepack serve` process. Its log (stderr) goes to DATA/../serve-N.log.
class ServerProcess {
 public:
  /// Start `cubepack serve --port 0 --data data ARGS` and wait for its "listening" line (or its exit), unless
  /// `wait` is false.
  ServerProcess(const fs::path& data, std::vector<std::string> args = {}, std::vector<std::string> env = {},
                bool wait = true) {
    static int counter = 0;
    log_ = data.parent_path() / (data.filename().string() + "-serve-" + std::to_string(++counter) + ".log");
    std::vector<std::string> argv = {CUBEPACK_BINARY, "serve", "--port", "0", "--data", data.string()};
    argv.insert(argv.end(), args.begin(), args.end());
    pid_ = fork();
    if (pid_ == 0) {
      const int fd = open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 2);
      const int null = open("/dev/null", O_WRONLY);
      dup2(null, 1);
      for (const auto& e : env) putenv(const_cast<char*>(e.c_str()));
      std::vector<char*> raw;
      for (auto& a : argv) raw.push_back(a.data());
      raw.push_back(nullptr);
      execv(raw[0], raw.data());
      _exit(127);
    }
    if (wait) waitForListening();
  }
  /// Wait (up to a minute) for the "listening" line, or the process's exit; true when it listens.
  bool waitForListening() {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < deadline) {
      for (const auto& line : logLines())
        if (line.value("event", "") == "listening") {
          port_ = line.value("port", 0);
          return true;
        }
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        pid_ = -1;
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  ~ServerProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  int port() const { return port_; }
  /// The log file (stderr) of this process.
  const fs::path& logPath() const { return log_; }
  bool listening() const { return port_ > 0; }
  /// The exit code when the process ended on its own before listening.
  std::optional<int> exitCode() const { return exit_code_; }

  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(60, 0);
    c.set_connection_timeout(5, 0);
    return c;
  }

  /// Every structured log line so far.
  std::vector<json> logLines() const {
    std::vector<json> out;
    std::istringstream in(readText(log_));
    for (std::string line; std::getline(in, line);) {
      auto j = json::parse(line, nullptr, false);
      if (!j.is_discarded()) out.push_back(j);
    }
    return out;
  }

  /// Send `signal` and wait for the process to end; returns its exit code (-1 when killed).
  int stop(int signal = SIGTERM) {
    if (pid_ <= 0) return exit_code_.value_or(-1);
    kill(pid_, signal);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return *exit_code_;
  }

 private:
  fs::path log_;
  pid_t pid_ = -1;
  int port_ = 0;
  std::optional<int> exit_code_;
};

inline json parseBody(const httplib::Result& r) {
  if (!r) return nullptr;
  return json::parse(r->body, nullptr, false);
}

/// Submit `job`; returns its id ("" on failure).
inline std::string submit(httplib::Client& c, const json& job) {
  auto r = c.Post("/api/jobs", job.dump(), "application/json");
  if (!r || r->status != 201) return "";
  return parseBody(r).value("id", "");
}

/// Poll the job until its status is one of `statuses` or `seconds` pass; returns the last job object.
inline json waitForStatus(httplib::Client& c, const std::string& id, const std::vector<std::string>& statuses,
                          double seconds = 120) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  json job;
  while (std::chrono::steady_clock::now() < deadline) {
    job = parseBody(c.Get("/api/jobs/" + id));
    if (job.is_object())
      for (const auto& s : statuses)
        if (job.value("status", "") == s) return job;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return job;
}

}  // namespace server_support
