#pragma once
// The Slurm commands the executor needs, run through the process runner and read: sbatch to submit a batch
// script (one job or an array), one squeue call for the state of every job of this user, scontrol requeue,
// scancel. Slurm's own configuration is found as its commands find it (SLURM_CONF, /etc/slurm).
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace cubepack::cluster {

/// A Slurm command failed: Slurm could not be reached, or refused the request. The message names the
/// command and gives what it said.
class SlurmError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A job (or array task, "123_4") as squeue lists it.
struct SlurmJobState {
  std::string state;   ///< PENDING, RUNNING, COMPLETED, FAILED, CANCELLED, NODE_FAIL, ...
  std::string reason;  ///< why it waits or ended (squeue's %r)
};

/// Still to run or running: the job is Slurm's to finish (also a requeued one waiting again).
[[nodiscard]] bool isActiveState(const std::string& state);

class SlurmClient {
 public:
  /// Submit `script` with these extra sbatch arguments (e.g. "--array=0-3%2"); returns the job id. Throws
  /// SlurmError with sbatch's message when it fails.
  std::string submit(const std::filesystem::path& script, const std::vector<std::string>& arguments);
  /// Every job of this user that Slurm still knows (array tasks one a line), by id. Throws SlurmError.
  std::map<std::string, SlurmJobState> jobs();
  /// Put a job back in the queue (it runs its script again). Throws SlurmError.
  void requeue(const std::string& id);
  /// Cancel a job (SIGTERM to its processes first, as Slurm does). Throws SlurmError.
  void cancel(const std::string& id);
};

/// The id in sbatch's "Submitted batch job 123" (or --parsable's "123;cluster"); empty if there is none.
[[nodiscard]] std::string parseSubmittedId(const std::string& sbatch_output);
/// squeue -h -o "%i|%T|%r" lines into jobs by id.
[[nodiscard]] std::map<std::string, SlurmJobState> parseQueue(const std::string& squeue_output);

}  // namespace cubepack::cluster
