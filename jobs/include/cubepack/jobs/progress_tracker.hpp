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

}  // namespace cubepack
