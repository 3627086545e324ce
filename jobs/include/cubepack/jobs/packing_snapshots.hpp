#pragma once
// The pictures and ParaView files of a vibrated-packing job (docs/architecture.md, "A job's outputs"): snapshots
// packing_0000.vtu, packing_0001.vtu, ... at the end of the pour, every `output.snapshots_every_cycles`
// vibration cycles and at the end, listed with their simulated times in packing.pvd (rewritten after each);
// at the end packing.vtu, packing.png, packing_orientation.png, packing_cn.png and density.png.
//
// When a snapshot is due is a function of consecutive progress records alone, so a resumed job knows from its
// restored series which snapshots were taken before its checkpoint; those after it are written again, with the
// same numbers and, the run being deterministic, the same contents.
#include <filesystem>
#include <string>
#include <vector>

#include "cubepack/analysis/packing_analysis.hpp"
#include "cubepack/jobs/job_config.hpp"
#include "cubepack/render/pvd_file.hpp"
#include "cubepack/snapshot.hpp"
#include "cubepack/vibrated_packing.hpp"

namespace cubepack {

class PackingSnapshots {
 public:
  /// `frequency`: the vibration frequency (Hz), so cycles can be counted.
  PackingSnapshots(std::filesystem::path folder, std::string name, const OutputConfig& output, double frequency);

  /// Whether a snapshot is taken at `record`, the record after `previous`; `vibration_start` (s) as the protocol
  /// has it (< 0 before the vibration).
  [[nodiscard]] bool due(const ProgressRecord& previous, const ProgressRecord& record, double vibration_start) const;

  /// Resuming: the snapshots the records of `series` took count as written.
  void replay(const std::vector<ProgressRecord>& series, double vibration_start);

  /// Write the next snapshot of the state at `record` (and its picture when asked), then packing.pvd.
  void write(const Snapshot& state, const ProgressRecord& record);

  /// The final outputs: the last snapshot, packing.vtu and the pictures.
  void writeFinal(const Snapshot& state, const std::vector<ProgressRecord>& series,
                  const analysis::PackingAnalysis& loose, const analysis::PackingAnalysis& final_packing);

 private:
  std::filesystem::path folder_;
  std::string name_;
  OutputConfig output_;
  double frequency_;
  std::vector<render::PvdEntry> entries_;
};

}  // namespace cubepack
