// A rigid body is its pose: the element spheres' world positions and the body's world angular velocity are
// derived from it once per step, with the largest sphere displacement since the contact lists were built.
#include <algorithm>
#include <cmath>

#include "simulation_state.hpp"

namespace cubepack {

double placeSpheres(Simulation::State& s, int b) {
  const Mat3 R = s.q[b].toRotationMatrix();
  s.w[b] = R * s.L_body[b].cwiseProduct(s.inv_inertia[b]);
  double moved2 = 0;
  for (int k = s.sphere_begin[b]; k < s.sphere_begin[b + 1]; ++k) {
    s.s_pos[k] = s.x[b] + R * s.s_local[k];
    moved2 = std::max(moved2, (s.s_pos[k] - s.s_pos_at_build[k]).squaredNorm());
  }
  return moved2;
}

void updateSpheres(Simulation::State& s) {
  const int n = s.bodyCount();
  double moved2 = 0;
#pragma omp parallel for num_threads(s.threads) schedule(static) reduction(max : moved2) if (n >= kParallelBodies)
  for (int b = 0; b < n; ++b) moved2 = std::max(moved2, placeSpheres(s, b));
  s.max_moved = std::sqrt(moved2);
}

}  // namespace cubepack
