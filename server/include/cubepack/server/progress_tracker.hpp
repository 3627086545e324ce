#pragma once
// Turns a running job's progress records into where it stands (JobProgress): its phase, latest values, the
// density at the end of the pour, and the fraction done of the protocol's expected simulated time.
#include "cubepack/server/job_record.hpp"
#include "cubepack/vibrated_packing.hpp"

namespace cubepack::server {

class ProgressTracker {
 public:
  /// `pour_min`, `relax_min`: the phases' shortest times (s); `vibration`: the vibration's duration (s).
  ProgressTracker(double pour_min, double vibration, double relax_min)
      : pour_min_(pour_min), vibration_(vibration), relax_min_(relax_min) {}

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

}  // namespace cubepack::server
