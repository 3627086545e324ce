#pragma once
// Packings built by hand for the renderer's tests: values of every drawn and written quantity are known.
#include <cmath>
#include <random>

#include "cubepack/snapshot.hpp"

namespace cubepack::constructed {

constexpr double kCubeEdge = 0.01;  // a (m)

inline ShapeTemplate cubeTemplate() {
  ShapeSpec spec;
  spec.type = ShapeSpec::Type::Cube;
  spec.sides = Vec3::Constant(kCubeEdge);
  spec.spheres_per_edge = 2;
  return makeTemplate(spec, 2500, MassModel::Solid);
}

/// nx x ny x nz aligned cubes in face contact (faces overlap by 1e-4 a) on a floor at z = 0, with the element
/// contacts of one real force evaluation: interior cubes touch 6 others, face cubes 5, edge cubes 4, corners 3
/// (the floor is not counted).
inline Snapshot alignedCrystal(int nx, int ny, int nz) {
  SimulationSettings settings;
  settings.gravity = Vec3::Zero();
  settings.threads = 1;
  Simulation sim(settings);
  const int shape = sim.addShape(cubeTemplate());
  const double s = kCubeEdge * (1 - 1e-4);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        BodyInit b;
        b.shape = shape;
        b.position = Vec3((i - (nx - 1) / 2.0) * s, (j - (ny - 1) / 2.0) * s, 0.5 * kCubeEdge + k * s);
        sim.addBody(b);
      }
  sim.step();
  ContainerSpec box;
  box.width = nx * kCubeEdge * 1.02;
  box.depth = ny * kCubeEdge * 1.02;
  return takeSnapshot(sim, box, Vec3::Zero());
}

/// nx x ny x nz cubes of random orientation on a lattice of spacing 1.8 a (more than the cube's diagonal, so no
/// two touch), resting above a floor at z = 0 in a box; no contacts.
inline Snapshot randomLattice(int nx, int ny, int nz, unsigned seed = 7) {
  Snapshot s;
  s.shapes.push_back(cubeTemplate());
  std::mt19937 random(seed);
  std::normal_distribution<double> normal;
  const double spacing = 1.8 * kCubeEdge;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        s.shape.push_back(0);
        s.position.push_back(Vec3((i - (nx - 1) / 2.0) * spacing, (j - (ny - 1) / 2.0) * spacing,
                                  0.9 * kCubeEdge + k * spacing));
        Quat q(normal(random), normal(random), normal(random), normal(random));
        s.orientation.push_back(q.normalized());
        s.velocity.push_back(Vec3(0, 0, 0.1 * k));
        s.angular_velocity.push_back(Vec3::Zero());
      }
  s.container.type = ContainerSpec::Type::Box;
  s.container.width = nx * spacing;
  s.container.depth = ny * spacing;
  return s;
}

}  // namespace cubepack::constructed
