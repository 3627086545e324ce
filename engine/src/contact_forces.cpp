// Contact forces: the contact law on every candidate pair (each pair writes only its own output), then each
// body sums its contacts in a fixed order. No two threads ever add into the same body, so the result does not
// depend on the thread count.
#include <algorithm>

#include "cubepack/contact_model.hpp"
#include "simulation_state.hpp"

namespace cubepack {

namespace {

void sphereSphereForces(Simulation::State& s, double& max_overlap) {
  const long pairs = static_cast<long>(s.pairs.size());
  const double dt = s.settings.time_step;
  double largest = 0;
#pragma omp parallel for num_threads(s.threads) schedule(static) reduction(max : largest) if (pairs >= kParallelItems)
  for (long p = 0; p < pairs; ++p) {
    const int i = s.pair_i[p], j = s.pairs.partner[p];
    const double ri = s.s_radius[i], rj = s.s_radius[j];
    const Vec3 d = s.periodicity.minimumImage(s.s_pos[j] - s.s_pos[i]);
    const double dist2 = d.squaredNorm();
    ContactOutput& out = s.pair_out[p];
    if (dist2 >= (ri + rj) * (ri + rj)) {
      s.pair_history[p].setZero();  // separated: the contact's history ends
      out = ContactOutput{};
      continue;
    }
    const int bi = s.s_body[i], bj = s.s_body[j];
    const double dist = std::sqrt(dist2);
    ContactKinematics k;
    k.normal = d / dist;
    k.overlap = ri + rj - dist;
    k.R_bar = ri * rj / (ri + rj);
    k.m_bar = 1.0 / (s.inv_mass[bi] + s.inv_mass[bj]);
    const Vec3 point = s.s_pos[i] + (ri - 0.5 * k.overlap) * k.normal;
    // Across a periodic boundary sphere j's image sits at s_pos[i] + d: its arm is taken from there.
    const Vec3 arm_i = point - s.x[bi], arm_j = (s.s_pos[j] - s.x[bj]) + (point - s.s_pos[i] - d);
    k.v_rel = s.v[bj] + s.w[bj].cross(arm_j) - s.v[bi] - s.w[bi].cross(arm_i);
    k.w_rel = s.w[bi] - s.w[bj];
    const ContactForce f = evaluateContact(k, s.particle_pair, dt, s.pair_history[p]);
    out.force_i = f.force;
    out.torque_i = arm_i.cross(f.force) + f.rolling_torque;
    out.torque_j = -arm_j.cross(f.force) - f.rolling_torque;
    out.overlap = k.overlap;
    largest = std::max(largest, k.overlap);
  }
  max_overlap = std::max(max_overlap, largest);
}

void sphereWallForces(Simulation::State& s, double& max_overlap) {
  const long contacts = static_cast<long>(s.wc_sphere.size());
  if (contacts == 0) return;
  const double dt = s.settings.time_step;
  const std::vector<Vec3>& shift = s.wall_shift_now;  // moveWalls
  const std::vector<Vec3>& wall_velocity = s.wall_velocity_now;
  double largest = 0;
#pragma omp parallel for num_threads(s.threads) schedule(static) reduction(max : largest) if (contacts >= kParallelItems)
  for (long c = 0; c < contacts; ++c) {
    const int i = s.wc_sphere[c], wall = s.wc_wall[c];
    const double r = s.s_radius[i];
    Vec3 normal;
    const double overlap = s.walls[wall].overlap(shift[wall], s.s_pos[i], r, normal);
    ContactOutput& out = s.wc_out[c];
    if (overlap <= 0) {
      s.wc_history[c].setZero();
      out = ContactOutput{};
      continue;
    }
    const int b = s.s_body[i];
    ContactKinematics k;
    k.normal = normal;
    k.overlap = overlap;
    k.R_bar = r;
    k.m_bar = 1.0 / s.inv_mass[b];
    const Vec3 point = s.s_pos[i] + (r - 0.5 * overlap) * k.normal;
    const Vec3 arm = point - s.x[b];
    k.v_rel = wall_velocity[wall] - s.v[b] - s.w[b].cross(arm);
    k.w_rel = s.w[b];
    const ContactForce f = evaluateContact(k, s.wall_pair, dt, s.wc_history[c]);
    out.force_i = f.force;
    out.torque_i = arm.cross(f.force) + f.rolling_torque;
    out.overlap = overlap;
    largest = std::max(largest, overlap);
  }
  max_overlap = std::max(max_overlap, largest);
}

}  // namespace

void computeForces(Simulation::State& s) {
  double max_overlap = s.stats.max_overlap;
  sphereSphereForces(s, max_overlap);
  sphereWallForces(s, max_overlap);
  s.stats.max_overlap = max_overlap;

  const int bodies = s.bodyCount();
  const Vec3 g = s.settings.gravity;
#pragma omp parallel for num_threads(s.threads) schedule(static) if (bodies >= kParallelBodies)
  for (int b = 0; b < bodies; ++b) {
    Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
    for (int e = s.incident_start[b]; e < s.incident_start[b + 1]; ++e) {
      const int entry = s.incident[e];
      if (entry < 0) {
        const ContactOutput& out = s.wc_out[-1 - entry];
        force += out.force_i;
        torque += out.torque_i;
      } else {
        const ContactOutput& out = s.pair_out[entry >> 1];
        if (entry & 1) {
          force -= out.force_i;
          torque += out.torque_j;
        } else {
          force += out.force_i;
          torque += out.torque_i;
        }
      }
    }
    s.F_contact[b] = force;
    s.F[b] = force + g / s.inv_mass[b];
    s.T[b] = torque;
  }
  s.forces_current = true;
}

}  // namespace cubepack
