// A rigid body is its pose: the element spheres' world positions and the body's world angular velocity are
// derived from it once per step, with the largest sphere displacement since the contact lists were built.
#include <algorithm>
#include <cmath>

#include "simulation_state.hpp"
#include "vec3_lanes.hpp"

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

namespace {

#if defined(__AVX__) && defined(EIGEN_VECTORIZE_FMA)
// x + R l for the active spheres a, a + 1, ... of a body four at a time, as Eigen computes it for one sphere
// with fused multiply-adds (EIGEN_VECTORIZE_FMA): the x and y rows R_i0 l_0, then fma(R_i1, l_1, .), then
// fma(R_i2, l_2, .), plus x_i; the z row x_2 + (R_20 l_0 + (R_21 l_1 + R_22 l_2)) without fusing. Returns the
// first sphere not placed (fewer than four left).
int placeFourAtATime(const Mat3& R, const Vec3& x, Spheres& spheres, int a, int end) {
  const auto lanes = [](double v) { return Lane4{0, 0, 0, 0} + v; };
  const Lane4 R00 = lanes(R(0, 0)), R01 = lanes(R(0, 1)), R02 = lanes(R(0, 2));
  const Lane4 R10 = lanes(R(1, 0)), R11 = lanes(R(1, 1)), R12 = lanes(R(1, 2));
  const Lane4 R20 = lanes(R(2, 0)), R21 = lanes(R(2, 1)), R22 = lanes(R(2, 2));
  for (; a + 4 <= end; a += 4) {
    const Vec3Lanes l = gather(spheres.shape_local.data(), spheres.active_local.data() + a);
    const Vec3Rows pos = rows({_mm256_fmadd_pd(R02, l.z, _mm256_fmadd_pd(R01, l.y, R00 * l.x)) + x.x(),
                               _mm256_fmadd_pd(R12, l.z, _mm256_fmadd_pd(R11, l.y, R10 * l.x)) + x.y(),
                               x.z() + (R20 * l.x + (R21 * l.y + R22 * l.z))});
    for (int k = 0; k < 4; ++k) storeTo(spheres.pos[spheres.active[a + k]], pos.xy[k], pos.z[k]);
  }
  return a;
}
#endif

}  // namespace

void placeActiveSpheres(Bodies& bodies, Spheres& spheres, int b) {
  const Mat3 R = bodies.q[b].toRotationMatrix();
  bodies.w[b] = R * bodies.L_body[b].cwiseProduct(bodies.inv_inertia[b]);
  int a = spheres.active_begin[b];
  const int end = spheres.active_begin[b + 1];
#if defined(__AVX__) && defined(EIGEN_VECTORIZE_FMA)
  a = placeFourAtATime(R, bodies.x[b], spheres, a, end);
#endif
  for (; a < end; ++a) spheres.pos[spheres.active[a]] = bodies.x[b] + R * spheres.shape_local[spheres.active_local[a]];
}

void boundSphereMotion(const Bodies& bodies, int b, SphereMotion& moved) {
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
