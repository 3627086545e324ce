#pragma once
// A one-node Slurm cluster of this machine for a test: munged (started only if none answers), slurmctld and
// slurmd with a slurm.conf in a folder of their own, found by the Slurm commands through SLURM_CONF (set in
// this process, so the servers and CLIs a test starts find it too). Stopped, by the pids it started, when the
// object goes. One cluster at a time on the machine: a lock file makes a second test wait.
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace test_support {

class SlurmCluster {
 public:
  SlurmCluster() {
    for (const char* daemon : {"/usr/sbin/slurmctld", "/usr/sbin/slurmd", "/usr/sbin/munged", "/usr/bin/sbatch"})
      if (!std::filesystem::exists(daemon)) {
        why_ = std::string(daemon) + " is missing: install slurm-wlm and munge (scripts/setup.sh)";
        return;
      }
    if (::geteuid() != 0) {
      why_ = "the one-node Slurm cluster runs its daemons as root (SlurmUser=root); run the test as root";
      return;
    }
    lock_ = ::open("/tmp/cubepack-slurm-cluster.lock", O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (lock_ < 0 || ::flock(lock_, LOCK_EX) != 0) {
      why_ = "cannot lock /tmp/cubepack-slurm-cluster.lock";
      return;
    }
    stopLeftovers();
    char pattern[] = "/tmp/cubepack-slurm-XXXXXX";
    if (!::mkdtemp(pattern)) {
      why_ = "cannot make the cluster's folder";
      return;
    }
    dir_ = pattern;
    std::filesystem::create_directories(dir_ / "state");
    std::filesystem::create_directories(dir_ / "spool");
    if (!startMunge()) return;
    writeConf();
    ::setenv("SLURM_CONF", conf().c_str(), 1);
    if (std::system("/usr/sbin/slurmctld") != 0 || std::system("/usr/sbin/slurmd") != 0) {
      why_ = "slurmctld or slurmd did not start; see " + dir_.string() + "/*.log";
      return;
    }
    pids_.push_back(readPid(dir_ / "slurmctld.pid"));
    pids_.push_back(readPid(dir_ / "slurmd.pid"));
    rememberPids();
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < deadline) {
      const std::string state = run("sinfo --noheader --format=%t");
      if (state.find("idle") != std::string::npos || state.find("mix") != std::string::npos) {
        ready_ = true;
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    why_ = "the node did not come up idle within a minute (sinfo: " + run("sinfo 2>&1") + ")";
  }

  ~SlurmCluster() {
    // Slurm's jobs first (their processes are slurmd's children), then the daemons.
    if (ready_) std::system("scancel --full --signal=KILL --me >/dev/null 2>&1; scancel --me >/dev/null 2>&1");
    for (auto it = pids_.rbegin(); it != pids_.rend(); ++it) stop(*it);
    if (munged_ > 0) stop(munged_);
    std::error_code ec;
    std::filesystem::remove(kPidList, ec);
    if (!dir_.empty() && !std::getenv("CUBEPACK_KEEP_TEST_FILES")) std::filesystem::remove_all(dir_, ec);
    if (lock_ >= 0) ::close(lock_);
  }
  SlurmCluster(const SlurmCluster&) = delete;
  SlurmCluster& operator=(const SlurmCluster&) = delete;

  /// True when the cluster runs; else why() says why not.
  bool ready() const { return ready_; }
  const std::string& why() const { return why_; }
  std::filesystem::path conf() const { return dir_ / "slurm.conf"; }
  const std::filesystem::path& folder() const { return dir_; }

  /// Run a shell command; its standard output.
  static std::string run(const std::string& command) {
    std::string out;
    if (FILE* p = ::popen(command.c_str(), "r")) {
      char buffer[4096];
      std::size_t n;
      while ((n = std::fread(buffer, 1, sizeof buffer, p)) > 0) out.append(buffer, n);
      ::pclose(p);
    }
    return out;
  }

 private:
  static constexpr const char* kPidList = "/tmp/cubepack-slurm-cluster.pids";

  static pid_t readPid(const std::filesystem::path& file) {
    for (int i = 0; i < 100; ++i) {
      std::ifstream in(file);
      pid_t pid = 0;
      if (in >> pid && pid > 0) return pid;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return -1;
  }

  static std::string commandOf(pid_t pid) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/comm");
    std::string name;
    in >> name;
    return name;
  }

  static void stop(pid_t pid) {
    if (pid <= 0) return;
    ::kill(pid, SIGTERM);
    for (int i = 0; i < 100 && ::kill(pid, 0) == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (::kill(pid, 0) == 0) ::kill(pid, SIGKILL);
  }

  void rememberPids() const {
    std::ofstream out(kPidList);
    for (const pid_t pid : pids_) out << pid << "\n";
  }

  /// The daemons of a cluster whose test was killed before it could stop them (their pids it left behind).
  static void stopLeftovers() {
    std::ifstream in(kPidList);
    pid_t pid = 0;
    while (in >> pid) {
      const std::string name = commandOf(pid);
      if (name == "slurmctld" || name == "slurmd") stop(pid);
    }
  }

  bool startMunge() {
    if (std::system("munge -n 2>/dev/null | unmunge >/dev/null 2>&1") == 0) return true;
    if (!std::filesystem::exists("/etc/munge/munge.key") &&
        std::system("mungekey --create --keyfile=/etc/munge/munge.key >/dev/null 2>&1 || "
                    "dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 2>/dev/null") != 0) {
      why_ = "cannot make /etc/munge/munge.key";
      return false;
    }
    std::system("chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key; "
                "mkdir -p /run/munge /var/lib/munge /var/log/munge; "
                "chown munge:munge /run/munge /var/lib/munge /var/log/munge; chmod 755 /run/munge");
    std::filesystem::remove("/run/munge/munged.pid");
    if (std::system("runuser -u munge -- /usr/sbin/munged") != 0) {
      why_ = "munged did not start (see /var/log/munge/munged.log)";
      return false;
    }
    munged_ = readPid("/run/munge/munged.pid");
    for (int i = 0; i < 100; ++i) {
      if (std::system("munge -n 2>/dev/null | unmunge >/dev/null 2>&1") == 0) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    why_ = "munged does not answer (see /var/log/munge/munged.log)";
    return false;
  }

  void writeConf() const {
    char host[256] = {};
    ::gethostname(host, sizeof host - 1);
    const std::string d = dir_.string();
    std::ofstream out(conf());
    out << "ClusterName=cubepacktest\nSlurmctldHost=" << host << "\n"
        << "SlurmUser=root\nSlurmdUser=root\nAuthType=auth/munge\n"
        // A requeued job waits this long before it may start again (120 s by default).
        << "AuthInfo=cred_expire=10\n"
        << "StateSaveLocation=" << d << "/state\nSlurmdSpoolDir=" << d << "/spool\n"
        << "SlurmctldPidFile=" << d << "/slurmctld.pid\nSlurmdPidFile=" << d << "/slurmd.pid\n"
        << "SlurmctldLogFile=" << d << "/slurmctld.log\nSlurmdLogFile=" << d << "/slurmd.log\n"
        << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
        << "SelectType=select/cons_tres\nSelectTypeParameters=CR_Core\n"
        << "JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n"
        << "ReturnToService=2\nMpiDefault=none\nKillWait=10\n"
        << "NodeName=" << host << " CPUs=" << std::thread::hardware_concurrency() << " State=UNKNOWN\n"
        << "PartitionName=debug Nodes=" << host << " Default=YES MaxTime=INFINITE State=UP\n";
  }

  std::filesystem::path dir_;
  std::string why_;
  bool ready_ = false;
  int lock_ = -1;
  std::vector<pid_t> pids_;
  pid_t munged_ = -1;
};

}  // namespace test_support
