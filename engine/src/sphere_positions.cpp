// A rigid body is its pose: the element spheres' world positions and the body's world angular velocity are
// derived from it once per step, with the largest sphere displacement since the contact lists were built.
#include <algorithm>
#include <cmath>

#include "simulation_state.hpp"

namespace cubepack {

double placeSpheres(Bodies& bodies, Spheres& spheres, int b) {
  const Mat3 R = bodies.q[b].toRotationMatrix();
  bodies.w[b] = R * bodies.L_body[b].cwiseProduct(bodies.inv_inertia[b]);
  double moved2 = 0;
  for (int k = bodies.sphere_begin[b]; k < bodies.sphere_begin[b + 1]; ++k) {
    spheres.pos[k] = bodies.x[b] + R * spheres.local[k];
    moved2 = std::max(moved2, (spheres.pos[k] - spheres.pos_at_build[k]).squaredNorm());
  }
  return moved2;
}

void updateSpheres(Bodies& bodies, Spheres& spheres, int threads) {
  const int n = bodies.count();
  double moved2 = 0;
#pragma omp parallel for num_threads(threads) schedule(static) reduction(max : moved2) if (n >= kParallelBodies)
  for (int b = 0; b < n; ++b) moved2 = std::max(moved2, placeSpheres(bodies, spheres, b));
  spheres.max_moved = std::sqrt(moved2);
}

}  // namespace cubepack
