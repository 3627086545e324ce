#pragma once
// checkpoint.h5: everything a vibrated-packing job needs to continue where it stopped. A VibratedPacking built
// from the same job, restore()d with `protocol` and `dynamics`, continues the run bit for bit: every double is
// stored as a native 64-bit float, so the round trip is exact.
#include <filesystem>
#include <string>
#include <vector>

#include "cubepack/simulation.hpp"
#include "cubepack/vibrated_packing.hpp"

namespace cubepack {

struct Checkpoint {
  std::string job_json;                 ///< the filled job, as JSON text
  ProtocolState protocol;               ///< phase and its timing
  Simulation::DynamicState dynamics;    ///< the simulation's evolving state
  std::vector<ProgressRecord> series;   ///< the progress records so far
  std::string runner_state;             ///< JSON text the job runner keeps (loose analysis, elapsed wall time)
};

/// Write `checkpoint` to `path` atomically: to `path`.tmp first, synced to disk, then renamed over `path`, so a
/// kill mid-write leaves the previous checkpoint intact. Throws std::runtime_error naming the path.
void writeCheckpoint(const std::filesystem::path& path, const Checkpoint& checkpoint);

/// Read a checkpoint; throws std::runtime_error naming the path and what is wrong (missing, not HDF5, not a
/// checkpoint, a dataset missing or of the wrong shape).
[[nodiscard]] Checkpoint readCheckpoint(const std::filesystem::path& path);

}  // namespace cubepack
