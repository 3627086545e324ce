#pragma once
// summary.json: the headline numbers of a finished vibrated-packing job (docs/architecture.md, "A job's outputs").
// Non-finite numbers (an empty sampling region gives NaN) are written as null; `units` maps each field to its
// unit.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cubepack/analysis/packing_analysis.hpp"
#include "cubepack/vibrated_packing.hpp"

namespace cubepack {

struct SummaryInputs {
  std::string job_name;
  analysis::PackingAnalysis loose;              ///< measured after pouring
  analysis::PackingAnalysis final_packing;      ///< measured at the end
  std::vector<ProgressRecord> series;           ///< every progress record
  double wall_time = 0;                         ///< (s)
  long steps = 0;                               ///< time steps taken (-)
  double element_sphere_steps_per_s = 0;        ///< every element sphere of every body, interior ones too (1/s)
  double body_steps_per_s = 0;                  ///< (1/s)
  double max_overlap = 0;                       ///< largest element overlap seen (m)
  double max_overlap_fraction_of_a = 0;         ///< the same over the length a (-)
  double time_step = 0;                         ///< (s)
  bool settle_timed_out = false;                ///< a phase ended at its max_time, not settled
};

/// Throughput of `steps` steps in `wall_time` seconds, counting every element sphere of every body.
struct Throughput {
  double element_sphere_steps_per_s = 0;  ///< (1/s)
  double body_steps_per_s = 0;            ///< (1/s)
};
[[nodiscard]] Throughput throughput(const Snapshot& snapshot, long steps, double wall_time);

/// The summary.json document.
[[nodiscard]] nlohmann::json summaryJson(const SummaryInputs& inputs);

}  // namespace cubepack
