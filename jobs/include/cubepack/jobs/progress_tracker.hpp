#pragma once
// Turns a running job's progress records into where it stands (JobProgress): its phase, latest values, the
// density at the end of the pour, and the fraction done of the protocol's expected simulated time.
#include <optional>
#include <string>

#include "cubepack/vibrated_packing.hpp"

namespace cubepack {

/// Where a running job stands, from its latest progress record.
struct JobProgress {
  std::optional<std::string> phase;        ///< "pour", "vibrate", "relax", "done"; empty before the first record
  double fraction = 0;                     ///< of the protocol's expected simulated time (-), 0..1
  double time = 0;                         ///< simulated time of the latest record (s)
  std::optional<double> density;           ///< packing density of the latest record (-)
  std::optional<double> loose_density;     ///< density at the end of the pour (-)
  std::optional<double> mean_cn;           ///< mean coordination number of the latest record (-)
  long records = 0;                        ///< progress records so far (-)
};

class ProgressTracker {
 public:
  /// The fraction done is of the job's shortest protocol: pour.min_time + the vibration + relax.min_time.
  explicit ProgressTracker(const PackingJob& job)
      : pour_min_(job.pour.settle.min_time), vibration_(job.vibration.duration()), relax_min_(job.relax.min_time) {}

  void add(const ProgressRecord& record);
  [[nodiscard]] const JobProgress& progress() const { return progress_; }

 private:
  double pour_min_, vibration_, relax_min_;
  double pour_end_ = -1;       ///< simulated time the pour ended (s), < 0 while pouring
  double vibration_end_ = -1;  ///< and the vibration
  bool have_last_ = false;
  Phase last_ = Phase::Pour;
  JobProgress progress_;
};

}  // namespace cubepack
