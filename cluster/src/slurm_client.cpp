#include "cubepack/cluster/slurm_client.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <sstream>

#include "cubepack/cluster/process_runner.hpp"

namespace cubepack::cluster {

namespace {

std::string trimmed(std::string text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  std::size_t start = 0;
  while (start < text.size() && std::isspace(static_cast<unsigned char>(text[start]))) ++start;
  return text.substr(start);
}

/// Run a Slurm command; throws SlurmError naming it, with its message, when it fails.
std::string run(const std::vector<std::string>& argv) {
  const ProcessResult r = runProcess(argv);
  if (r.exit_code == 0) return r.out;
  std::string said = trimmed(r.err.empty() ? r.out : r.err);
  if (said.empty()) said = "exit code " + std::to_string(r.exit_code);
  throw SlurmError(argv.front() + " failed: " + said +
                   (r.exit_code == 127 ? " (is Slurm installed on this machine and on PATH?)" : ""));
}

}  // namespace

bool isActiveState(const std::string& state) {
  static constexpr std::array<std::string_view, 12> kActive = {
      "PENDING", "CONFIGURING", "RUNNING", "COMPLETING", "REQUEUED", "REQUEUE_HOLD", "REQUEUE_FED",
      "RESIZING", "SUSPENDED", "SIGNALING", "STOPPED", "STAGE_OUT"};
  return std::find(kActive.begin(), kActive.end(), state) != kActive.end();
}

std::string parseSubmittedId(const std::string& sbatch_output) {
  const std::string text = trimmed(sbatch_output);
  const auto at = text.rfind("Submitted batch job ");
  std::string id = at == std::string::npos ? text : text.substr(at + 20);
  id = id.substr(0, id.find_first_of("; \n"));
  const bool digits = !id.empty() && std::all_of(id.begin(), id.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
  return digits ? id : "";
}

std::map<std::string, SlurmJobState> parseQueue(const std::string& squeue_output) {
  std::map<std::string, SlurmJobState> jobs;
  std::istringstream lines(squeue_output);
  std::string line;
  while (std::getline(lines, line)) {
    const auto first = line.find('|');
    if (first == std::string::npos) continue;
    const auto second = line.find('|', first + 1);
    SlurmJobState s;
    s.state = trimmed(line.substr(first + 1, second == std::string::npos ? std::string::npos : second - first - 1));
    if (second != std::string::npos) s.reason = trimmed(line.substr(second + 1));
    // squeue may add a qualifier ("CANCELLED by 0").
    s.state = s.state.substr(0, s.state.find(' '));
    jobs[trimmed(line.substr(0, first))] = s;
  }
  return jobs;
}

std::string SlurmClient::submit(const std::filesystem::path& script, const std::vector<std::string>& arguments) {
  std::vector<std::string> argv = {"sbatch", "--parsable"};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  argv.push_back(script.string());
  const std::string out = run(argv);
  const std::string id = parseSubmittedId(out);
  if (id.empty()) throw SlurmError("sbatch gave no job id: " + trimmed(out));
  return id;
}

std::map<std::string, SlurmJobState> SlurmClient::jobs() {
  return parseQueue(run({"squeue", "--me", "--noheader", "--array", "--states=all", "--format=%i|%T|%r"}));
}

void SlurmClient::requeue(const std::string& id) { run({"scontrol", "requeue", id}); }

void SlurmClient::cancel(const std::string& id) { run({"scancel", id}); }

}  // namespace cubepack::cluster
