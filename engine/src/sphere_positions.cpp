// A rigid body is its pose: the element spheres' world positions and the body's world angular velocity are
// derived from it once per step, with the largest sphere displacement since the contact lists were built.
#include <algorithm>
#include <cmath>

#include "simulation_state.hpp"

namespace cubepack {

void placeSpheres(Bodies& bodies, Spheres& spheres, int b, SphereMotion& moved) {
  const Mat3 R = bodies.q[b].toRotationMatrix();
  bodies.w[b] = R * bodies.L_body[b].cwiseProduct(bodies.inv_inertia[b]);
  for (int k = bodies.sphere_begin[b]; k < bodies.sphere_begin[b + 1]; ++k) {
    spheres.pos[k] = bodies.x[b] + R * spheres.local(k, bodies.shape[b]);
    const Vec3 d = spheres.pos[k] - spheres.pos_at_build[k];
    moved.largest = std::max(moved.largest, d.squaredNorm());
    moved.add(d);
  }
}

void placeActiveSpheres(Bodies& bodies, Spheres& spheres, int b, SphereMotion& moved) {
  const Mat3 R = bodies.q[b].toRotationMatrix();
  bodies.w[b] = R * bodies.L_body[b].cwiseProduct(bodies.inv_inertia[b]);
  for (int a = spheres.active_begin[b]; a < spheres.active_begin[b + 1]; ++a) {
    spheres.pos[spheres.active[a]] = bodies.x[b] + R * spheres.shape_local[spheres.active_local[a]];
  }
  // Since the reference: a sphere at distance l from the centre moves by at most |dx| + 2 sin(theta/2) l when
  // the body moves by dx and turns by theta; sin(theta/2) is the length of the vector part of the turn's
  // quaternion. The margin covers rounding.
  const Quat turn = bodies.q_at_reference[b].conjugate() * bodies.q[b];
  const Vec3 shift = bodies.x[b] - bodies.x_at_reference[b];
  const double turned = 2 * turn.vec().norm() * bodies.reach[b];
  moved.largest = std::max(moved.largest, (shift.norm() + turned) * (1 + 1e-9) + 1e-12);
  moved.add(shift, turned * (1 + 1e-9) + 1e-12);
}

void updateSpheres(Bodies& bodies, Spheres& spheres, ThreadTeam* team) {
  const int n = bodies.count();
  struct alignas(64) Slot { SphereMotion moved; };
  Slot slots[ThreadTeam::kMaxSize];
  const int members = membersFor(team, n >= kParallelBodies);
  forEachMember(team, members, [&](int t, int nt) {
    SphereMotion moved;
    for (int b = shareBegin(n, t, nt), end = shareBegin(n, t + 1, nt); b < end; ++b) placeSpheres(bodies, spheres, b, moved);
    slots[t].moved = moved;
  });
  SphereMotion moved;
  for (int t = 0; t < members; ++t) moved.merge(slots[t].moved);
  moved.largest = std::sqrt(moved.largest);
  spheres.moved = moved;
  spheres.moved_exact = true;
  // The new reference: the bounds of the coming steps start from these exact displacements, not from the
  // build's poses, so that once they first allow a rebuild the next steps' do not all allow one too.
  spheres.moved_at_reference = moved;
  bodies.x_at_reference = bodies.x;
  bodies.q_at_reference = bodies.q;
}

void findActiveSpheres(const Bodies& bodies, Spheres& spheres, const PairContacts& pairs,
                       const WallContacts& wall_contacts) {
  std::vector<char> in_list(spheres.count(), 0);
  for (std::size_t p = 0; p < pairs.size(); ++p) in_list[pairs.first[p]] = in_list[pairs.list.partner[p]] = 1;
  for (int sphere : wall_contacts.sphere) in_list[sphere] = 1;
  const int n = bodies.count();
  spheres.active_begin.assign(n + 1, 0);
  spheres.active.clear();
  spheres.active_local.clear();
  for (int b = 0; b < n; ++b) {
    for (int k = bodies.sphere_begin[b]; k < bodies.sphere_begin[b + 1]; ++k)
      if (in_list[k]) {
        spheres.active.push_back(k);
        spheres.active_local.push_back(spheres.shape_local_begin[bodies.shape[b]] + spheres.element[k]);
      }
    spheres.active_begin[b + 1] = static_cast<int>(spheres.active.size());
  }
}

}  // namespace cubepack
