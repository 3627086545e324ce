#include "cubepack/server/progress_record_json.hpp"

#include <cmath>

#include "cubepack/io/series_csv.hpp"

namespace cubepack::server {

namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

nlohmann::json progressRecordJson(const ProgressRecord& r, long seq) {
  return {{"seq", seq},
          {"step", r.step},
          {"time", number(r.time)},
          {"phase", phaseName(r.phase)},
          {"density", number(r.density)},
          {"density_error", number(r.density_error)},
          {"mean_cn", number(r.mean_cn)},
          {"kinetic_energy", number(r.kinetic_energy)},
          {"bed_height", number(r.bed_height)},
          {"container_displacement",
           {number(r.container_displacement.x()), number(r.container_displacement.y()),
            number(r.container_displacement.z())}}};
}

std::vector<nlohmann::json> seriesRecordsJson(const std::filesystem::path& series_csv) {
  std::vector<nlohmann::json> out;
  if (!std::filesystem::exists(series_csv)) return out;
  const std::vector<ProgressRecord> rows = readSeriesCsv(series_csv);
  out.reserve(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) out.push_back(progressRecordJson(rows[i], static_cast<long>(i)));
  return out;
}

}  // namespace cubepack::server
