#pragma once
// Fan-out of progress records to any number of watchers. Each job that may still run has a channel holding
// its records once, as JSON text; a watcher keeps only its position in it and waits for more. A watcher that
// goes away leaves nothing behind, and a record costs the same however many watch.
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace cubepack::server {

class ProgressChannel {
 public:
  /// Append record number `seq` (0-based); a record already held (replayed on resume) is ignored.
  void publish(long seq, std::string record_json);
  /// No more records: the job ended with `status` ("done", "failed", "cancelled"), or empty when the server stops.
  void close(std::optional<std::string> status);

  struct Batch {
    std::vector<std::string> records;       ///< from the asked position on
    bool closed = false;                    ///< and no more will come
    std::optional<std::string> end_status;  ///< when closed: how the job ended
  };
  /// The records from `next` on; waits up to `timeout` when there are none yet and the channel is open.
  [[nodiscard]] Batch waitFrom(std::size_t next, std::chrono::milliseconds timeout);

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::string> records_;
  bool closed_ = false;
  std::optional<std::string> end_status_;
};

class ProgressHub {
 public:
  /// The channel of a job that is queued or running (created when missing).
  std::shared_ptr<ProgressChannel> open(const std::string& id);
  /// The job's channel, or null when the job is not queued or running (its records are all in series.csv).
  [[nodiscard]] std::shared_ptr<ProgressChannel> find(const std::string& id);
  /// Close the job's channel and forget it; watchers still holding it read it to its end.
  void close(const std::string& id, std::optional<std::string> status);
  /// Close every channel without an end status (the server is stopping).
  void closeAll();

 private:
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<ProgressChannel>> channels_;
};

}  // namespace cubepack::server
