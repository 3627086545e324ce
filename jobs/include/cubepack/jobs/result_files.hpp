#pragma once
// The names of the files in a job's folder (docs/architecture.md, "A job's outputs"), in one place: the runner
// writes them under these names, the CLI lists them, and the API serves these and no other paths.
#include <string>
#include <string_view>
#include <vector>

namespace cubepack::result_file {

inline constexpr const char* kJob = "job.json";                   ///< the job as run, defaults filled in
inline constexpr const char* kSeries = "series.csv";              ///< one row per progress record
inline constexpr const char* kSummary = "summary.json";           ///< the headline numbers
inline constexpr const char* kResult = "result.h5";               ///< final state, series, analyses, checkpoint
inline constexpr const char* kVtu = "packing.vtu";                ///< final packing for ParaView
inline constexpr const char* kPvd = "packing.pvd";                ///< the snapshots over time
inline constexpr const char* kPicture = "packing.png";            ///< coloured as the job asks
inline constexpr const char* kOrientationPicture = "packing_orientation.png";
inline constexpr const char* kCnPicture = "packing_cn.png";
inline constexpr const char* kDensityPlot = "density.png";        ///< density against time
inline constexpr const char* kWallOrderPlot = "wall_order.png";   ///< order against the distance from the walls
inline constexpr const char* kCheckpoint = "checkpoint.h5";       ///< state to resume from (not served)
inline constexpr const char* kLoose = "loose.h5";                 ///< the state after the pour (not served)
inline constexpr const char* kTrajectory = "trajectory.csv";      ///< explicit-body jobs' record

/// The fixed names a finished vibrated-packing job has, in the order the job object lists them (snapshots
/// follow them).
[[nodiscard]] const std::vector<std::string>& servedNames();

/// packing_NNNN.vtu (or .png, as `extension` says), snapshot `index` (0..9999).
[[nodiscard]] std::string snapshotName(int index, std::string_view extension = "vtu");

/// True for the names the API serves: servedNames() and the snapshots packing_NNNN.vtu; nothing
/// else, so a request can never name another path.
[[nodiscard]] bool isServed(std::string_view name);

}  // namespace cubepack::result_file
