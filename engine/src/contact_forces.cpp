// Contact forces: the contact law on every candidate pair (each pair writes only its own output), then each
// body sums its contacts in a fixed order. No two threads ever add into the same body, so the result does not
// depend on the thread count. On one thread the law's results are added into the bodies' sums as they come,
// which is the same order (see computeForces) without a second pass over every body's contacts.
#include <algorithm>

#include "contact_lanes.hpp"
#include "simulation_state.hpp"

namespace cubepack {

namespace {

// Where the law's results go besides each contact's output: with `force` set, added into the bodies' contact
// force and torque sums as each contact is evaluated (the one-thread path of computeForces).
struct BodySums {
  Vec3* force = nullptr;
  Vec3* torque = nullptr;
};

// Touching contacts waiting for their law, in groups of four (contact_lanes.hpp): their kinematics, and what
// the scatter needs besides the law's result. Filled lane by lane and evaluated when full, so that the lanes'
// stores are long done when the law loads them as vectors.
struct LaneBatch {
  static constexpr int kGroups = 8, kSize = 4 * kGroups;
  ContactLanes k[kGroups];
  int count = 0;
  long index[kSize];   ///< pair or wall contact
  int body_i[kSize], body_j[kSize];
  Vec3 arm_i[kSize], arm_j[kSize];
  double overlap[kSize];
  BodySums sums;

  ContactLanes& lanes(int slot) { return k[slot >> 2]; }

  // Evaluate the law on the waiting contacts and write each one's output and history. Never inlined: the one
  // compiled copy serves every call, so the compiler's choice of fused multiply-adds is the same for every
  // contact, whether its batch is flushed full or at the end of a thread's share.
  __attribute__((noinline)) void flush(const PairParameters& law, double dt, std::vector<ContactOutput>& out,
                                       std::vector<ContactTorques>& torques, std::vector<Vec3>& history,
                                       bool two_bodies) {
    if (count == 0) return;
    const int groups = (count + 3) / 4;
    if (count % 4) k[groups - 1].pad(count % 4);
    for (int g = 0; g < groups; ++g) {
      ContactLanesOut f;
      evaluateContactLanes(k[g], law, dt, f);
      for (int l = 0; l < 4 && 4 * g + l < count; ++l) {
        const int slot = 4 * g + l;
        const Vec3 force(f.fx[l], f.fy[l], f.fz[l]), rolling(f.mx[l], f.my[l], f.mz[l]);
        ContactOutput& o = out[index[slot]];
        o.force_i = force;
        o.overlap = overlap[slot];
        history[index[slot]] = Vec3(k[g].tx[l], k[g].ty[l], k[g].tz[l]);
        const Vec3 torque_i = arm_i[slot].cross(force) + rolling;
        const Vec3 torque_j = two_bodies ? Vec3(-arm_j[slot].cross(force) - rolling) : Vec3::Zero();
        if (sums.force) {
          sums.force[body_i[slot]] += force;
          sums.torque[body_i[slot]] += torque_i;
          if (two_bodies) {
            sums.force[body_j[slot]] -= force;
            sums.torque[body_j[slot]] += torque_j;
          }
        } else {
          torques[index[slot]] = {torque_i, torque_j};
        }
      }
    }
    count = 0;
  }
};

// The pairs of [begin, end) that need the contact law or just separated: those whose spheres may overlap
// (the test of sphereSphereForces with a relative margin of 1e-12, so it never drops a pair that test keeps)
// and those touching at the last step. Written to `out` in order, without a branch per pair: most candidates
// are apart, and which ones is no pattern a branch predictor can learn. Returns their number. With
// kOneRadius every sphere has radius `one_radius`, and the radii are not read: loads of a partner's data are
// what the search waits for, in no order the cache can foresee.
template <bool kPeriodic, bool kOneRadius>
int pairsToEvaluate(const Periodicity& periodicity, const Spheres& spheres, const PairContacts& pairs, long begin,
                    long end, double one_radius, long* out) {
  const int* first = pairs.first.data();
  const int* partner = pairs.list.partner.data();
  const unsigned char* touching = pairs.touching.data();
  const double* radius = spheres.radius.data();
  const Vec3* pos = spheres.pos.data();
  int n = 0;
  for (long p = begin; p < end; ++p) {
    const int i = first[p], j = partner[p];
    Vec3 d = pos[j] - pos[i];
    if constexpr (kPeriodic) d = periodicity.minimumImage(d);
    const double reach = kOneRadius ? one_radius + one_radius : radius[i] + radius[j];
    const bool near = d.x() * d.x() + d.y() * d.y() + d.z() * d.z() < reach * reach * (1 + 1e-12);
    out[n] = p;
    n += near | (touching[p] != 0);
  }
  return n;
}

// Called by every member of the team with its share of the pairs; `largest` is the member's own.
void sphereSphereForces(const Model& m, const Bodies& bodies, const Spheres& spheres, PairContacts& pairs,
                        long begin, long end, double& largest, BodySums sums = {}) {
  const double dt = m.settings.time_step;
  LaneBatch batch;
  batch.sums = sums;
  const bool one_radius = spheres.min_radius == spheres.max_radius;  // mono-sized element spheres
  const double r = spheres.min_radius;
  constexpr long kChunk = 512;
  long selected[kChunk];
  for (long chunk = begin; chunk < end; chunk += kChunk) {
    const long chunk_end = std::min(end, chunk + kChunk);
    const int count =
        m.periodicity.any()
            ? (one_radius ? pairsToEvaluate<true, true>(m.periodicity, spheres, pairs, chunk, chunk_end, r, selected)
                          : pairsToEvaluate<true, false>(m.periodicity, spheres, pairs, chunk, chunk_end, r, selected))
            : (one_radius ? pairsToEvaluate<false, true>(m.periodicity, spheres, pairs, chunk, chunk_end, r, selected)
                          : pairsToEvaluate<false, false>(m.periodicity, spheres, pairs, chunk, chunk_end, r, selected));
    for (int s = 0; s < count; ++s) {
      const long p = selected[s];
      const int i = pairs.first[p], j = pairs.list.partner[p];
      const double ri = one_radius ? r : spheres.radius[i], rj = one_radius ? r : spheres.radius[j];
      const Vec3 d = m.periodicity.minimumImage(spheres.pos[j] - spheres.pos[i]);
      const double dist2 = d.squaredNorm();
      if (dist2 >= (ri + rj) * (ri + rj)) {
        // Apart: nothing is written, unless the pair just separated, whose history ends.
        if (pairs.touching[p]) {
          pairs.history[p].setZero();
          pairs.touching[p] = 0;
        }
        continue;
      }
      pairs.touching[p] = 1;
      const int bi = spheres.body[i], bj = spheres.body[j];
      const double dist = std::sqrt(dist2);
      const Vec3 normal = d / dist;
      const double overlap = ri + rj - dist;
      const Vec3 point = spheres.pos[i] + (ri - 0.5 * overlap) * normal;
      // Across a periodic boundary sphere j's image sits at pos[i] + d: its arm is taken from there.
      const int l = batch.count++;
      const Vec3 arm_i = point - bodies.x[bi], arm_j = (spheres.pos[j] - bodies.x[bj]) + (point - spheres.pos[i] - d);
      batch.lanes(l).set(l & 3, normal, overlap, ri * rj / (ri + rj), 1.0 / (bodies.inv_mass[bi] + bodies.inv_mass[bj]),
                  bodies.v[bj] + bodies.w[bj].cross(arm_j) - bodies.v[bi] - bodies.w[bi].cross(arm_i),
                  bodies.w[bi] - bodies.w[bj], pairs.history[p],
                  m.particle_pair.damping_per_pair ? pairs.damping[p] : 1.0);
      batch.index[l] = p;
      batch.body_i[l] = bi;
      batch.body_j[l] = bj;
      batch.arm_i[l] = arm_i;
      batch.arm_j[l] = arm_j;
      batch.overlap[l] = overlap;
      if (batch.count == LaneBatch::kSize) batch.flush(m.particle_pair, dt, pairs.out, pairs.torques, pairs.history, true);
      largest = std::max(largest, overlap);
    }
  }
  batch.flush(m.particle_pair, dt, pairs.out, pairs.torques, pairs.history, true);
}

void sphereWallForces(const Model& m, const Bodies& bodies, const Spheres& spheres, WallContacts& contacts,
                      const Walls& walls, long begin, long end, double& largest, BodySums sums = {}) {
  const double dt = m.settings.time_step;
  LaneBatch batch;
  batch.sums = sums;
  for (long c = begin; c < end; ++c) {
    const int i = contacts.sphere[c], wall = contacts.wall[c];
    const double r = spheres.radius[i];
    Vec3 normal;
    const double overlap = walls.geometry[wall].overlap(walls.shift[wall], spheres.pos[i], r, normal);
    if (overlap <= 0) {
      if (contacts.touching[c]) {
        contacts.history[c].setZero();
        contacts.touching[c] = 0;
      }
      continue;
    }
    contacts.touching[c] = 1;
    const int b = spheres.body[i];
    const Vec3 point = spheres.pos[i] + (r - 0.5 * overlap) * normal;
    const Vec3 arm = point - bodies.x[b];
    const int l = batch.count++;
    batch.lanes(l).set(l & 3, normal, overlap, r, 1.0 / bodies.inv_mass[b], walls.velocity[wall] - bodies.v[b] - bodies.w[b].cross(arm),
                bodies.w[b], contacts.history[c], m.wall_pair.damping_per_pair ? contacts.damping[c] : 1.0);
    batch.index[l] = c;
    batch.body_i[l] = b;
    batch.arm_i[l] = arm;
    batch.overlap[l] = overlap;
    if (batch.count == LaneBatch::kSize) batch.flush(m.wall_pair, dt, contacts.out, contacts.torques, contacts.history, false);
    largest = std::max(largest, overlap);
  }
  batch.flush(m.wall_pair, dt, contacts.out, contacts.torques, contacts.history, false);
}

// Body b's force and torque: its touching contacts summed in incidence order (pairs by index, then walls).
// A contact not touching adds a signed zero (its output, possibly stale, times 0), which leaves the sums
// bitwise as they were: they start at +0, and no sum of finite terms started at +0 is ever -0. Adding it
// instead of branching on `touching` and on the side spares a branch the predictor cannot learn.
inline void sumBody(const Model& m, Bodies& bodies, const PairContacts& pairs, const WallContacts& wall_contacts,
                    int b) {
  Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
  for (int e = bodies.incident_start[b]; e < bodies.incident_start[b + 1]; ++e) {
    const int entry = bodies.incident[e];
    if (entry < 0) {  // the walls come after the pairs: one change of this branch per body
      if (!wall_contacts.touching[-1 - entry]) continue;
      force += wall_contacts.out[-1 - entry].force_i;
      torque += wall_contacts.torques[-1 - entry].torque_i;
    } else {
      const int p = entry >> 1;
      const ContactTorques& t = pairs.torques[p];
      const double on = pairs.touching[p];  // 1 or 0
      const double sign = entry & 1 ? -on : on;
      force += sign * pairs.out[p].force_i;  // -x added is bitwise x subtracted
      torque += on * (entry & 1 ? t.torque_j : t.torque_i);
    }
  }
  bodies.F_contact[b] = force;
  bodies.F[b] = force + m.settings.gravity / bodies.inv_mass[b];
  bodies.T[b] = torque;
}

// The first body of thread t's share of the gather: bodies split so that each thread sums about as many
// contact entries (plus a fixed cost per body for the kick), not as many bodies. Which thread sums a body
// never changes its result.
int gatherSplit(const Bodies& bodies, int t, int threads) {
  constexpr long kBodyCost = 8;  // a body's kick and check, in contact entries
  const int n = bodies.count();
  const std::vector<int>& start = bodies.incident_start;
  const long total = start[n] + kBodyCost * n;
  const long target = total * t / threads;
  int lo = 0, hi = n;  // the first b with start[b] + kBodyCost b >= target
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    if (start[mid] + kBodyCost * mid < target) lo = mid + 1; else hi = mid;
  }
  return lo;
}

}  // namespace

int computeForces(const Model& m, Bodies& bodies, const Spheres& spheres, PairContacts& pairs,
                  WallContacts& wall_contacts, const Walls& walls, StepStats& stats, ThreadTeam* team,
                  double kick_dt) {
  const int n = bodies.count();
  const long pair_count = static_cast<long>(pairs.size()), wall_count = static_cast<long>(wall_contacts.size());
  const int members = membersFor(team, n >= kParallelBodies || pair_count >= kParallelItems);
  struct alignas(64) Slot {
    double largest = 0;
    int bad = 0;
  };
  Slot slots[ThreadTeam::kMaxSize];
  if (m.particle_pair.damping_per_pair || m.wall_pair.damping_per_pair)
    pairDampingShares(m, bodies, spheres, pairs, wall_contacts, walls, team);
  if (members == 1) {
    // The law's results go into the sums as they come: contacts in the order of the pairs' index, then of the
    // walls', which is each body's incidence order, so the sums are bitwise those of sumBody.
    std::fill(bodies.F_contact.begin(), bodies.F_contact.end(), Vec3::Zero());
    std::fill(bodies.T.begin(), bodies.T.end(), Vec3::Zero());
    const BodySums sums{bodies.F_contact.data(), bodies.T.data()};
    double largest = 0;
    sphereSphereForces(m, bodies, spheres, pairs, 0, pair_count, largest, sums);
    sphereWallForces(m, bodies, spheres, wall_contacts, walls, 0, wall_count, largest, sums);
    stats.max_overlap = std::max(stats.max_overlap, largest);
    int bad = -1;
    for (int b = 0; b < n; ++b) {
      bodies.F[b] = bodies.F_contact[b] + m.settings.gravity / bodies.inv_mass[b];
      if (kick_dt > 0) {
        kickBody(bodies, b, 0.5 * kick_dt);
        if (bad < 0 && !finiteBody(bodies, b)) bad = b;
      }
    }
    return bad;
  }
  // One team for the whole stage: the contact laws of pairs and walls (no barrier between them), one barrier,
  // then the per-body sums and kicks.
  forEachMember(team, members, [&](int t, int nt) {
    double largest = 0;
    sphereSphereForces(m, bodies, spheres, pairs, shareBegin(pair_count, t, nt), shareBegin(pair_count, t + 1, nt), largest);
    sphereWallForces(m, bodies, spheres, wall_contacts, walls, shareBegin(wall_count, t, nt),
                     shareBegin(wall_count, t + 1, nt), largest);
    if (nt > 1) team->barrier();
    int bad = n;
    for (int b = gatherSplit(bodies, t, nt), end = gatherSplit(bodies, t + 1, nt); b < end; ++b) {
      sumBody(m, bodies, pairs, wall_contacts, b);
      if (kick_dt > 0) {
        kickBody(bodies, b, 0.5 * kick_dt);
        if (bad == n && !finiteBody(bodies, b)) bad = b;
      }
    }
    slots[t].largest = largest;
    slots[t].bad = bad;
  });
  int bad = n;
  for (int t = 0; t < members; ++t) {
    stats.max_overlap = std::max(stats.max_overlap, slots[t].largest);
    bad = std::min(bad, slots[t].bad);
  }
  return bad < n ? bad : -1;
}

}  // namespace cubepack
