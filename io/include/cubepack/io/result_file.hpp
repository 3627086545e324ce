#pragma once
// result.h5: a finished vibrated-packing job in one HDF5 file, readable by h5py. SI units; every dataset has a
// `units` attribute ("-" for dimensionless), every numeric attribute a `<name>_units` attribute beside it.
//
//   /                 attributes format ("cubepack-result-1"), version, job (the filled job, JSON text),
//                     shape_count
//   /state            attribute time; position (N x 3), orientation (N x 4, w x y z, shape frame -> world),
//                     velocity (N x 3), angular_velocity (N x 3, world), shape (N, template index)
//   /state/contacts   the element contacts: body_i, body_j (< 0: wall -1 - body_j), sphere_i, sphere_j,
//                     point, normal, force (C x 3), overlap (C)
//   /container        attributes type ("box", "cylinder", "periodic"), width, depth, diameter, floor_z,
//                     container_offset (3)
//   /shape            template 0 (further templates: /shape_1, /shape_2, ...): centres (K x 3, principal
//                     frame), radii (K), surface (K, uint8); attributes type, sides (3), mass, inertia (3,
//                     principal), shape_to_principal (4, w x y z), shape_centre (3), volume, volume_error and
//                     the rest of the template (spec and mass properties), so that it is rebuilt exactly
//   /series           one dataset per ProgressRecord field; phase as an int with a `phase_names` attribute
//   /analysis/final, /analysis/loose
//                     the PackingAnalysis, one group per member, datasets named after the struct fields
//   /checkpoint       optional: the last checkpoint (as checkpoint.h5 holds it), so the job can be continued
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cubepack/analysis/packing_analysis.hpp"
#include "cubepack/io/checkpoint_file.hpp"
#include "cubepack/snapshot.hpp"
#include "cubepack/vibrated_packing.hpp"

namespace cubepack {

/// What result.h5 holds, apart from the analysis (which `cubepack analyze` recomputes from the snapshot).
struct ResultFile {
  std::string job_json;                   ///< the filled job, JSON text
  std::string version;                    ///< program version that wrote the file (filled in on reading)
  Snapshot snapshot;                      ///< the final state: bodies, templates, contacts, container
  std::vector<ProgressRecord> series;     ///< every progress record
  std::optional<Checkpoint> checkpoint;   ///< the last checkpoint, if one was stored
};

/// The measured packings written under /analysis.
struct ResultAnalyses {
  std::optional<analysis::PackingAnalysis> final_packing;  ///< after relaxing: /analysis/final
  std::optional<analysis::PackingAnalysis> loose_packing;  ///< after pouring: /analysis/loose
};

/// Write (or overwrite) result.h5; `result.version` is ignored (the program's own is written). Throws
/// std::runtime_error naming the path.
void writeResultFile(const std::filesystem::path& path, const ResultFile& result, const ResultAnalyses& analyses = {});

/// Read the job, snapshot, series and checkpoint back; throws std::runtime_error naming the path and what is wrong.
[[nodiscard]] ResultFile readResultFile(const std::filesystem::path& path);

}  // namespace cubepack
