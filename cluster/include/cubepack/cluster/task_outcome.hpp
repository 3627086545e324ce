#pragma once
// What became of a Slurm task once Slurm no longer runs it, from its state and the exit record its batch
// script keeps in the job's folder: a line "started ..." when an attempt begins and "exited CODE" when it ends.
// Exit 0 is done; 2 (bad input) is final; 1 (a failure) is tried once more, then failed with the end of the
// task's log; a task stopped by a signal (killed, preempted, its node lost) is requeued and resumes from its
// checkpoint.
#include <filesystem>
#include <optional>
#include <string>

namespace cubepack::cluster {

inline constexpr const char* kExitRecord = "slurm-exit.txt";   ///< the attempts of a task, in its folder
inline constexpr const char* kTaskLog = "slurm.log";           ///< the task's output, appended across attempts
inline constexpr const char* kAttemptStarted = "started";
inline constexpr const char* kAttemptExited = "exited";

/// What the exit record holds.
struct ExitRecord {
  int attempts = 0;                 ///< attempts started
  int failures = 0;                 ///< attempts that exited 1
  std::optional<int> last_exit;     ///< the last attempt's exit code; none if it has not ended (or was killed)
};

[[nodiscard]] ExitRecord readExitRecord(const std::filesystem::path& folder);

enum class TaskVerdict {
  Active,     ///< Slurm is running it or will
  Done,       ///< exited 0
  BadInput,   ///< exited 2: final
  Retry,      ///< failed once: run again
  Failed,     ///< failed again, or gone without a word
  Resume,     ///< stopped by a signal or its node: requeue, it goes on from its checkpoint
  Cancelled,  ///< cancelled in Slurm
};

/// The most a task is requeued after signals before it counts as failed (a task that never gets through).
inline constexpr int kMaxAttempts = 10;

/// `state`: the task's Slurm state, or none when Slurm no longer knows it.
[[nodiscard]] TaskVerdict taskVerdict(const std::optional<std::string>& state, const ExitRecord& record);

/// The last `lines` lines of the task's log, for a failure's message.
[[nodiscard]] std::string logTail(const std::filesystem::path& folder, int lines = 12);

}  // namespace cubepack::cluster
