#pragma once
// What a finished vibrated-packing job found: the loose and the final packing measured (densities with their
// errors, coordination, RDF, order, contact types, bed height), its series, and how the run went. summary.json,
// the CLI's closing lines and the server's job record are all written from it.
#include <vector>

#include "cubepack/analysis/packing_analysis.hpp"
#include "cubepack/snapshot.hpp"
#include "cubepack/vibrated_packing.hpp"

namespace cubepack {

struct PackingResult {
  analysis::PackingAnalysis loose;              ///< measured after pouring
  analysis::PackingAnalysis final_packing;      ///< measured at the end
  std::vector<ProgressRecord> series;           ///< every progress record
  double wall_time = 0;                         ///< (s), over every session of a resumed job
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

}  // namespace cubepack
