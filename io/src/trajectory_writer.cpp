#include "cubepack/io/trajectory_writer.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "cubepack/simulation.hpp"
#include "write_error.hpp"

namespace cubepack {

TrajectoryWriter::TrajectoryWriter(const std::filesystem::path& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw writeError(path_);
  if (std::fprintf(file_, "%s\n", kHeader) < 0) throw writeError(path_);
}

TrajectoryWriter::~TrajectoryWriter() {
  if (file_) std::fclose(file_);
}

void TrajectoryWriter::write(const Simulation& simulation) {
  const long step = simulation.stepCount();
  const double time = simulation.time();
  for (int i = 0; i < simulation.bodyCount(); ++i) {
    const Vec3 x = simulation.position(i);
    const Quat q = simulation.orientation(i);
    const Vec3 v = simulation.velocity(i);
    const Vec3 w = simulation.angularVelocity(i);
    const double fc = simulation.contactForce(i).norm();
    const int n = std::fprintf(file_,
                               "%ld,%.17g,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
                               "%.17g,%.17g\n",
                               step, time, i, x.x(), x.y(), x.z(), q.w(), q.x(), q.y(), q.z(), v.x(), v.y(), v.z(),
                               w.x(), w.y(), w.z(), fc);
    if (n < 0) throw writeError(path_);
  }
  ++records_;
}

void TrajectoryWriter::close() {
  if (!file_) return;
  const bool failed = std::ferror(file_) != 0;
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed || close_failed) throw writeError(path_);
}

}  // namespace cubepack
