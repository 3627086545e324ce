#include "cubepack/cluster/task_outcome.hpp"

#include <deque>
#include <fstream>
#include <sstream>

#include "cubepack/cluster/slurm_client.hpp"

namespace cubepack::cluster {

ExitRecord readExitRecord(const std::filesystem::path& folder) {
  ExitRecord record;
  std::ifstream in(folder / kExitRecord);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == kAttemptStarted) {
      ++record.attempts;
      record.last_exit.reset();
    } else if (word == kAttemptExited) {
      int code = -1;
      if (words >> code) {
        record.last_exit = code;
        if (code == 1) ++record.failures;
      }
    }
  }
  return record;
}

TaskVerdict taskVerdict(const std::optional<std::string>& state, const ExitRecord& record) {
  if (state && isActiveState(*state)) return TaskVerdict::Active;
  if (record.last_exit == 0) return TaskVerdict::Done;
  // scancel: cubepack checkpointed on its SIGTERM (143), but the job is not to go on.
  if (state == "CANCELLED") return TaskVerdict::Cancelled;
  if (record.last_exit == 2) return TaskVerdict::BadInput;
  if (record.last_exit == 1) return record.failures <= 1 ? TaskVerdict::Retry : TaskVerdict::Failed;
  if (record.attempts == 0) return TaskVerdict::Failed;  // never started, and Slurm no longer has it
  // Killed (no exit line, or 128 + a signal), preempted, timed out or lost with its node.
  return record.attempts < kMaxAttempts ? TaskVerdict::Resume : TaskVerdict::Failed;
}

std::string logTail(const std::filesystem::path& folder, int lines) {
  std::ifstream in(folder / kTaskLog);
  std::deque<std::string> tail;
  std::string line;
  while (std::getline(in, line)) {
    tail.push_back(line);
    if (static_cast<int>(tail.size()) > lines) tail.pop_front();
  }
  std::string out;
  for (const auto& l : tail) out += (out.empty() ? "" : "\n") + l;
  return out;
}

}  // namespace cubepack::cluster
