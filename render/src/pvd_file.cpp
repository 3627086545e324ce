#include "cubepack/render/pvd_file.hpp"

#include <cstdio>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace cubepack::render {

namespace {

/// The file name as an XML attribute value.
std::string escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

void writePvd(const std::filesystem::path& path, const std::vector<PvdEntry>& entries) {
  std::filesystem::path aside = path;
  aside += ".tmp";
  {
    std::ofstream out(aside);
    out << "<?xml version=\"1.0\"?>\n"
           "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
           "  <Collection>\n";
    for (const PvdEntry& e : entries) {
      char time[32];
      std::snprintf(time, sizeof time, "%.17g", e.time);  // round-trips the double
      out << "    <DataSet timestep=\"" << time << "\" group=\"\" part=\"0\" file=\"" << escaped(e.file) << "\"/>\n";
    }
    out << "  </Collection>\n</VTKFile>\n";
    out.close();  // the bytes reach the file here: a full disk shows now
    if (!out) {
      const std::string reason = std::strerror(errno);
      std::error_code ignored;
      std::filesystem::remove(aside, ignored);
      throw std::runtime_error("cannot write " + path.string() + ": " + reason);
    }
  }
  std::filesystem::rename(aside, path);
}

}  // namespace cubepack::render
