#pragma once
// Everything the analysis needs of a packing at one instant, detached from the Simulation.
#include <vector>

#include "cubepack/container.hpp"
#include "cubepack/shape.hpp"
#include "cubepack/simulation.hpp"

namespace cubepack {

struct Snapshot {
  double time = 0;                         ///< (s)
  std::vector<ShapeTemplate> shapes;       ///< templates, indexed by `shape`
  std::vector<int> shape;                  ///< template of each body
  std::vector<Vec3> position;              ///< centre of mass (m)
  std::vector<Quat> orientation;           ///< shape frame -> world
  std::vector<Vec3> velocity;              ///< (m/s)
  std::vector<Vec3> angular_velocity;      ///< world frame (rad/s)
  std::vector<ContactRecord> contacts;     ///< element contacts with positive overlap (walls: body_j < 0)
  ContainerSpec container;                 ///< the container at rest
  Vec3 container_offset = Vec3::Zero();    ///< its displacement at `time` (m)

  int bodyCount() const { return static_cast<int>(position.size()); }
};

/// The current state of a simulation in a container.
[[nodiscard]] Snapshot takeSnapshot(const Simulation& sim, const ContainerSpec& container, const Vec3& container_offset);

}  // namespace cubepack
