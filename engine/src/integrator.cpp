// Velocity Verlet for translation; for rotation a symplectic splitting of the free rigid body
// (docs/physics.md §3): the free rotor H = sum_k L_k^2 / (2 I_k) is split into its three terms, each of which is
// an exact rotation about one principal axis, composed symmetrically as R1(h/2) R2(h/2) R3(h) R2(h/2) R1(h/2).
// It conserves |L| exactly and the energy of a free asymmetric body to O(h^2) with no drift; torques enter
// as kicks of the angular momentum in the two half steps.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "simulation_state.hpp"

namespace cubepack {

namespace {

// Exact flow of L_k^2/(2 I_k) for time tau: the body turns by phi = tau L_k / I_k about principal axis k,
// so the body-frame angular momentum turns by -phi about it.
inline void rotateAboutAxis(int k, double tau, const Vec3& inv_inertia, Vec3& L, Quat& q) {
  const double phi = tau * L[k] * inv_inertia[k];
  const double c = std::cos(phi), s = std::sin(phi);
  const int a = (k + 1) % 3, b = (k + 2) % 3;
  const double La = L[a], Lb = L[b];
  L[a] = c * La + s * Lb;
  L[b] = -s * La + c * Lb;
  const double ch = std::cos(0.5 * phi), sh = std::sin(0.5 * phi);
  Quat turn(ch, 0, 0, 0);
  turn.vec()[k] = sh;
  q = q * turn;
}

}  // namespace

namespace {

inline void driftBody(Bodies& bodies, int b, double dt) {
  bodies.x[b] += dt * bodies.v[b];
  Vec3& L = bodies.L_body[b];
  Quat& q = bodies.q[b];
  const Vec3& inv_I = bodies.inv_inertia[b];
  if (bodies.isotropic[b]) {
    // Equal moments (cubes, spheres): the free rotor turns rigidly about the constant omega.
    const Vec3 omega = L * inv_I.x();
    const double angle = omega.norm() * dt;
    if (angle > 0) q = (q * Quat(Eigen::AngleAxisd(angle, omega.normalized()))).normalized();
    return;
  }
  rotateAboutAxis(0, 0.5 * dt, inv_I, L, q);
  rotateAboutAxis(1, 0.5 * dt, inv_I, L, q);
  rotateAboutAxis(2, dt, inv_I, L, q);
  rotateAboutAxis(1, 0.5 * dt, inv_I, L, q);
  rotateAboutAxis(0, 0.5 * dt, inv_I, L, q);
  q.normalize();
}

}  // namespace

void kickBody(Bodies& bodies, int b, double h) {
  bodies.v[b] += (h * bodies.inv_mass[b]) * bodies.F[b];
  bodies.L_body[b] += h * (bodies.q[b].conjugate() * bodies.T[b]);
}

bool finiteBody(const Bodies& bodies, int b) {
  return bodies.x[b].allFinite() && bodies.v[b].allFinite() && bodies.L_body[b].allFinite() &&
         bodies.q[b].coeffs().allFinite();
}

void kickDriftAndPlace(Bodies& bodies, Spheres& spheres, double dt, ThreadTeam* team) {
  const int n = bodies.count();
  struct alignas(64) Slot { SphereMotion moved; };
  Slot slots[ThreadTeam::kMaxSize];
  const int members = membersFor(team, n >= kParallelBodies);
  // With the active lists known only their spheres are placed, and `moved` holds bounds; otherwise all, exactly.
  const bool bounds = spheres.bounds_known;
  forEachMember(team, members, [&](int t, int members) {
    SphereMotion moved;
    const int begin = shareBegin(n, t, members), end = shareBegin(n, t + 1, members);
    // All the share's bodies moved before any sphere is placed: a body's turn is a chain of square roots, a
    // sine and divisions that the placing of its spheres waits for, and the processor overlaps it with the
    // next bodies' turns but not across the long placing in between. No body's motion reads another's, so the
    // results are the same.
    for (int b = begin; b < end; ++b) {
      kickBody(bodies, b, 0.5 * dt);
      driftBody(bodies, b, dt);
    }
    if (bounds) {
      // The bounds after all the placing, for the same reason: each is a chain of a quaternion product and
      // two square roots, which the processor overlaps with the next bodies' only without the placing in
      // between. The bounds are added in the same order, so `moved` is the same.
      for (int b = begin; b < end; ++b) placeActiveSpheres(bodies, spheres, b);
      for (int b = begin; b < end; ++b) boundSphereMotion(bodies, b, moved);
    } else {
      for (int b = begin; b < end; ++b) placeSpheres(bodies, spheres, b, moved);
    }
    slots[t].moved = moved;
  });
  SphereMotion moved;  // min, max: the same for any split among threads
  for (int t = 0; t < members; ++t) moved.merge(slots[t].moved);
  if (bounds)
    moved.offsetBy(spheres.moved_at_reference);  // the motion since the reference on top of that up to it
  else
    moved.largest = std::sqrt(moved.largest);
  spheres.moved = moved;
  spheres.moved_exact = !bounds;
}

void reportNonFinite(const Bodies& bodies, int bad, long step) {
  std::ostringstream what;
  const char* field = !bodies.x[bad].allFinite() ? "position" : !bodies.v[bad].allFinite() ? "velocity" : "rotation";
  what << "step " << step << ": body " << bad << " has a non-finite " << field
       << " (the time step is probably too large for the contact stiffness)";
  throw SimulationError(step, bad, what.str());
}

}  // namespace cubepack
