#pragma once
// Follows a job's series.csv as a job running elsewhere (on a cluster node) writes it, turning each new row
// into the progress record a local job would have published: the same JSON, the same numbering.
#include <filesystem>
#include <functional>

#include "cubepack/vibrated_packing.hpp"

namespace cubepack::server {

class SeriesFollower {
 public:
  explicit SeriesFollower(std::filesystem::path series_csv) : path_(std::move(series_csv)) {}

  /// Call `record(seq, row)` for each row written since the last call. A row being written (the last line
  /// not yet ended) waits for the next call.
  void poll(const std::function<void(long seq, const ProgressRecord& record)>& record);
  [[nodiscard]] long next() const { return next_; }

 private:
  std::filesystem::path path_;
  std::uintmax_t size_seen_ = 0;
  long next_ = 0;
};

}  // namespace cubepack::server
