#include "cubepack/server/progress_record_json.hpp"

#include <cmath>

#include "cubepack/io/series_csv.hpp"
#include "cubepack/jobs/json_number.hpp"

namespace cubepack::server {

nlohmann::json progressRecordJson(const ProgressRecord& r, long seq) {
  return {{"seq", seq},
          {"step", r.step},
          {"time", jsonNumber(r.time)},
          {"phase", phaseName(r.phase)},
          {"density", jsonNumber(r.density)},
          {"density_error", jsonNumber(r.density_error)},
          {"mean_cn", jsonNumber(r.mean_cn)},
          {"kinetic_energy", jsonNumber(r.kinetic_energy)},
          {"bed_height", jsonNumber(r.bed_height)},
          {"container_displacement",
           {jsonNumber(r.container_displacement.x()), jsonNumber(r.container_displacement.y()),
            jsonNumber(r.container_displacement.z())}}};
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
