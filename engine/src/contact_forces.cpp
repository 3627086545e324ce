// Contact forces: the contact law on every candidate pair (each pair writes only its own output), then each
// body sums its contacts in a fixed order. No two threads ever add into the same body, so the result does not
// depend on the thread count.
#include <algorithm>

#include "cubepack/contact_model.hpp"
#include "simulation_state.hpp"

namespace cubepack {

namespace {

void sphereSphereForces(const Model& m, const Bodies& bodies, const Spheres& spheres, PairContacts& pairs,
                        double& max_overlap) {
  const long count = static_cast<long>(pairs.size());
  const double dt = m.settings.time_step;
  double largest = 0;
#pragma omp parallel for num_threads(m.threads) schedule(static) reduction(max : largest) if (count >= kParallelItems)
  for (long p = 0; p < count; ++p) {
    const int i = pairs.first[p], j = pairs.list.partner[p];
    const double ri = spheres.radius[i], rj = spheres.radius[j];
    const Vec3 d = m.periodicity.minimumImage(spheres.pos[j] - spheres.pos[i]);
    const double dist2 = d.squaredNorm();
    ContactOutput& out = pairs.out[p];
    if (dist2 >= (ri + rj) * (ri + rj)) {
      pairs.history[p].setZero();  // separated: the contact's history ends
      out = ContactOutput{};
      continue;
    }
    const int bi = spheres.body[i], bj = spheres.body[j];
    const double dist = std::sqrt(dist2);
    ContactKinematics k;
    k.normal = d / dist;
    k.overlap = ri + rj - dist;
    k.R_bar = ri * rj / (ri + rj);
    k.m_bar = 1.0 / (bodies.inv_mass[bi] + bodies.inv_mass[bj]);
    const Vec3 point = spheres.pos[i] + (ri - 0.5 * k.overlap) * k.normal;
    // Across a periodic boundary sphere j's image sits at pos[i] + d: its arm is taken from there.
    const Vec3 arm_i = point - bodies.x[bi], arm_j = (spheres.pos[j] - bodies.x[bj]) + (point - spheres.pos[i] - d);
    k.v_rel = bodies.v[bj] + bodies.w[bj].cross(arm_j) - bodies.v[bi] - bodies.w[bi].cross(arm_i);
    k.w_rel = bodies.w[bi] - bodies.w[bj];
    const ContactForce f = evaluateContact(k, m.particle_pair, dt, pairs.history[p]);
    out.force_i = f.force;
    out.torque_i = arm_i.cross(f.force) + f.rolling_torque;
    out.torque_j = -arm_j.cross(f.force) - f.rolling_torque;
    out.overlap = k.overlap;
    largest = std::max(largest, k.overlap);
  }
  max_overlap = std::max(max_overlap, largest);
}

void sphereWallForces(const Model& m, const Bodies& bodies, const Spheres& spheres, WallContacts& contacts,
                      const Walls& walls, double& max_overlap) {
  const long count = static_cast<long>(contacts.size());
  if (count == 0) return;
  const double dt = m.settings.time_step;
  double largest = 0;
#pragma omp parallel for num_threads(m.threads) schedule(static) reduction(max : largest) if (count >= kParallelItems)
  for (long c = 0; c < count; ++c) {
    const int i = contacts.sphere[c], wall = contacts.wall[c];
    const double r = spheres.radius[i];
    Vec3 normal;
    const double overlap = walls.geometry[wall].overlap(walls.shift[wall], spheres.pos[i], r, normal);
    ContactOutput& out = contacts.out[c];
    if (overlap <= 0) {
      contacts.history[c].setZero();
      out = ContactOutput{};
      continue;
    }
    const int b = spheres.body[i];
    ContactKinematics k;
    k.normal = normal;
    k.overlap = overlap;
    k.R_bar = r;
    k.m_bar = 1.0 / bodies.inv_mass[b];
    const Vec3 point = spheres.pos[i] + (r - 0.5 * overlap) * k.normal;
    const Vec3 arm = point - bodies.x[b];
    k.v_rel = walls.velocity[wall] - bodies.v[b] - bodies.w[b].cross(arm);
    k.w_rel = bodies.w[b];
    const ContactForce f = evaluateContact(k, m.wall_pair, dt, contacts.history[c]);
    out.force_i = f.force;
    out.torque_i = arm.cross(f.force) + f.rolling_torque;
    out.overlap = overlap;
    largest = std::max(largest, overlap);
  }
  max_overlap = std::max(max_overlap, largest);
}

}  // namespace

void computeForces(const Model& m, Bodies& bodies, const Spheres& spheres, PairContacts& pairs,
                   WallContacts& wall_contacts, const Walls& walls, StepStats& stats) {
  double max_overlap = stats.max_overlap;
  sphereSphereForces(m, bodies, spheres, pairs, max_overlap);
  sphereWallForces(m, bodies, spheres, wall_contacts, walls, max_overlap);
  stats.max_overlap = max_overlap;

  const int n = bodies.count();
  const Vec3 g = m.settings.gravity;
#pragma omp parallel for num_threads(m.threads) schedule(static) if (n >= kParallelBodies)
  for (int b = 0; b < n; ++b) {
    Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
    for (int e = bodies.incident_start[b]; e < bodies.incident_start[b + 1]; ++e) {
      const int entry = bodies.incident[e];
      if (entry < 0) {
        const ContactOutput& out = wall_contacts.out[-1 - entry];
        force += out.force_i;
        torque += out.torque_i;
      } else {
        const ContactOutput& out = pairs.out[entry >> 1];
        if (entry & 1) {
          force -= out.force_i;
          torque += out.torque_j;
        } else {
          force += out.force_i;
          torque += out.torque_i;
        }
      }
    }
    bodies.F_contact[b] = force;
    bodies.F[b] = force + g / bodies.inv_mass[b];
    bodies.T[b] = torque;
  }
}

}  // namespace cubepack
