#include "cubepack/snapshot.hpp"

namespace cubepack {

Snapshot takeSnapshot(const Simulation& sim, const ContainerSpec& container, const Vec3& container_offset) {
  Snapshot s;
  s.time = sim.time();
  for (int k = 0; k < sim.shapeCount(); ++k) s.shapes.push_back(sim.shape(k));
  const int n = sim.bodyCount();
  s.shape.resize(n);
  s.position.resize(n);
  s.orientation.resize(n);
  s.velocity.resize(n);
  s.angular_velocity.resize(n);
  for (int b = 0; b < n; ++b) {
    s.shape[b] = sim.bodyShape(b);
    s.position[b] = sim.position(b);
    s.orientation[b] = sim.orientation(b);
    s.velocity[b] = sim.velocity(b);
    s.angular_velocity[b] = sim.angularVelocity(b);
  }
  s.contacts = sim.contacts();
  s.container = container;
  s.container_offset = container_offset;
  return s;
}

}  // namespace cubepack
