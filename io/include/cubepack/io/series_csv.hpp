#pragma once
// series.csv: one row per progress record (docs/physics.md §6). Columns (the header): step, time (s), phase (its
// name), density and density_error (-), mean_cn (-), kinetic_energy (J), bed_height (m), container_dx,
// container_dy, container_dz (container displacement, m). Numbers are written with 17 significant digits, so
// the file holds the records exactly.
#include <cstdio>
#include <filesystem>
#include <vector>

#include "cubepack/vibrated_packing.hpp"

namespace cubepack {

/// Appends rows as a job produces them: the header on opening, each row flushed as it is written, so that a
/// reader (or a killed job) sees every record so far.
class SeriesCsvWriter {
 public:
  static constexpr const char* kHeader =
      "step,time,phase,density,density_error,mean_cn,kinetic_energy,bed_height,container_dx,container_dy,"
      "container_dz";

  /// Create (or truncate) the file and write the header; throws std::runtime_error if it cannot.
  explicit SeriesCsvWriter(const std::filesystem::path& path);
  ~SeriesCsvWriter();
  SeriesCsvWriter(const SeriesCsvWriter&) = delete;
  SeriesCsvWriter& operator=(const SeriesCsvWriter&) = delete;

  /// Write one row and flush it; throws std::runtime_error if writing fails.
  void append(const ProgressRecord& record);
  /// Close; throws std::runtime_error if writing failed at any point.
  void close();

  long rows() const { return rows_; }

 private:
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
  long rows_ = 0;
};

/// Write the whole series at once.
void writeSeriesCsv(const std::filesystem::path& path, const std::vector<ProgressRecord>& series);

/// Read series.csv back; throws std::runtime_error naming the path and line of a malformed row.
[[nodiscard]] std::vector<ProgressRecord> readSeriesCsv(const std::filesystem::path& path);

}  // namespace cubepack
