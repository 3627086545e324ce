#include "cubepack/io/series_csv.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "write_error.hpp"

namespace cubepack {

namespace {

Phase phaseFromName(const std::string& name) {
  for (Phase p : {Phase::Pour, Phase::Vibrate, Phase::Relax, Phase::Done}) {
    if (name == phaseName(p)) return p;
  }
  throw std::invalid_argument("unknown phase \"" + name + "\"");
}

/// The whole field as a number; strtod reads what %.17g writes, "nan" and "inf" included.
double parseDouble(const std::string& field) {
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(field.c_str(), &end);
  if (field.empty() || *end != '\0') throw std::invalid_argument("\"" + field + "\" is not a number");
  return value;
}

long parseLong(const std::string& field) {
  char* end = nullptr;
  const long value = std::strtol(field.c_str(), &end, 10);
  if (field.empty() || *end != '\0') throw std::invalid_argument("\"" + field + "\" is not an integer");
  return value;
}

}  // namespace

SeriesCsvWriter::SeriesCsvWriter(const std::filesystem::path& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw writeError(path_);
  if (std::fprintf(file_, "%s\n", kHeader) < 0 || std::fflush(file_) != 0) throw writeError(path_);
}

SeriesCsvWriter::~SeriesCsvWriter() {
  if (file_) std::fclose(file_);
}

void SeriesCsvWriter::append(const ProgressRecord& r) {
  if (!file_) throw std::runtime_error("cannot write " + path_.string() + ": already closed");
  const Vec3& d = r.container_displacement;
  const int n = std::fprintf(file_, "%ld,%.17g,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", r.step, r.time,
                             phaseName(r.phase), r.density, r.density_error, r.mean_cn, r.kinetic_energy,
                             r.bed_height, d.x(), d.y(), d.z());
  if (n < 0 || std::fflush(file_) != 0) throw writeError(path_);
  ++rows_;
}

void SeriesCsvWriter::close() {
  if (!file_) return;
  const bool failed = std::ferror(file_) != 0;
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed || close_failed) throw writeError(path_);
}

void writeSeriesCsv(const std::filesystem::path& path, const std::vector<ProgressRecord>& series) {
  SeriesCsvWriter writer(path);
  for (const ProgressRecord& r : series) writer.append(r);
  writer.close();
}

std::vector<ProgressRecord> readSeriesCsv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string() + ": " + std::strerror(errno));
  std::string line;
  if (!std::getline(in, line) || line != SeriesCsvWriter::kHeader)
    throw std::runtime_error(path.string() + ": line 1 is not the series.csv header");
  std::vector<ProgressRecord> series;
  for (int line_number = 2; std::getline(in, line); ++line_number) {
    if (line.empty()) continue;
    try {
      std::vector<std::string> fields;
      std::stringstream row(line);
      for (std::string field; std::getline(row, field, ',');) fields.push_back(field);
      if (fields.size() != 11) throw std::invalid_argument(std::to_string(fields.size()) + " fields, not 11");
      ProgressRecord r;
      r.step = parseLong(fields[0]);
      r.time = parseDouble(fields[1]);
      r.phase = phaseFromName(fields[2]);
      r.density = parseDouble(fields[3]);
      r.density_error = parseDouble(fields[4]);
      r.mean_cn = parseDouble(fields[5]);
      r.kinetic_energy = parseDouble(fields[6]);
      r.bed_height = parseDouble(fields[7]);
      r.container_displacement = Vec3(parseDouble(fields[8]), parseDouble(fields[9]), parseDouble(fields[10]));
      series.push_back(r);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(path.string() + ": line " + std::to_string(line_number) + ": " + e.what());
    }
  }
  return series;
}

}  // namespace cubepack
