#pragma once
// trajectory.csv: every body's state at each record, so that analytic checks can be run on a job's output.
#include <cstdio>
#include <filesystem>
#include <string>

namespace cubepack {

class Simulation;

/// Writes one row per body per record, SI units, numbers with 17 significant digits so that the file holds
/// the state exactly and two runs that agree bit for bit give identical files. Columns (the header):
/// step, time (s), body (index), x y z (centre of mass, m), qw qx qy qz (orientation, shape frame -> world),
/// vx vy vz (m/s), wx wy wz (angular velocity, world frame, rad/s), fc (magnitude of the total contact force, N).
class TrajectoryWriter {
 public:
  static constexpr const char* kHeader = "step,time,body,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,fc";

  /// Create (or truncate) the file and write the header; throws std::runtime_error if it cannot.
  explicit TrajectoryWriter(const std::filesystem::path& path);
  ~TrajectoryWriter();
  TrajectoryWriter(const TrajectoryWriter&) = delete;
  TrajectoryWriter& operator=(const TrajectoryWriter&) = delete;

  /// Append the current state of every body.
  void write(const Simulation& simulation);

  /// Flush and close; throws std::runtime_error if writing failed at any point.
  void close();

  long records() const { return records_; }

 private:
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
  long records_ = 0;
};

}  // namespace cubepack
