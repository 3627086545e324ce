// Contact forces: the contact law on every candidate pair (each pair writes only its own output), then each
// body's sum of its touching contacts, always in the same order: pairs by index, then walls by index. On one
// thread the law's results are added into the sums as they come, which is that order; on several, each thread
// lists what each contact it evaluated adds to each of its two bodies, in a list for the thread that sums that
// body, and after a barrier each thread sums its own bodies from the lists meant for it, the threads' lists in
// turn. No two threads ever add into the same body, so the result does not depend on the thread count.
#include <algorithm>

#include "contact_lanes.hpp"
#include "simulation_state.hpp"

namespace cubepack {

namespace {

// Where each evaluated contact goes besides its output and history: on one thread straight into the bodies'
// contact force and torque sums; on several, into the sums of this member's bodies whose terms all come from
// its own contacts, and into this member's lists of shares for every other body, one list for each member that
// sums bodies (MemberShares).
struct ContactSink {
  Vec3* force = nullptr;   ///< the sums
  Vec3* torque = nullptr;
  ContactShares* shares = nullptr;     ///< this member's (several threads), or null
  const MemberShares* split = nullptr;  ///< (several threads)
  int member = 0;

  void add(int body, const Vec3& f, const Vec3& t) const {
    const int u = split->owner[body];
    if (u == member && !split->mixed[body]) {
      force[body] += f;
      torque[body] += t;
    } else {
      shares->to[u].push_back({body, f, t});
    }
  }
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
  ContactSink sink;

  ContactLanes& lanes(int slot) { return k[slot >> 2]; }

  // Evaluate the law on the waiting contacts and write each one's output and history. Never inlined: the one
  // compiled copy serves every call, so the compiler's choice of fused multiply-adds is the same for every
  // contact, whether its batch is flushed full or at the end of a thread's share.
  __attribute__((noinline)) void flush(const PairParameters& law, double dt, std::vector<ContactOutput>& out,
                                       std::vector<Vec3>& history, bool two_bodies) {
    if (count == 0) return;
    const int groups = (count + 3) / 4;
    if (count % 4) k[groups - 1].pad(count % 4);
    // One loop for each kind of sink: with the test inside it, the compiler merged the two ways of adding into
    // one slower for both.
    if (sink.shares)
      evaluateAndAdd<true>(groups, law, dt, out, history, two_bodies);
    else
      evaluateAndAdd<false>(groups, law, dt, out, history, two_bodies);
    count = 0;
  }

  template <bool kSeveralThreads>
  [[gnu::always_inline]] void evaluateAndAdd(int groups, const PairParameters& law, double dt,
                                             std::vector<ContactOutput>& out, std::vector<Vec3>& history,
                                             bool two_bodies) {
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
        if constexpr (!kSeveralThreads) {
          sink.force[body_i[slot]] += force;
          sink.torque[body_i[slot]] += torque_i;
          if (two_bodies) {
            sink.force[body_j[slot]] -= force;
            sink.torque[body_j[slot]] += torque_j;
          }
        } else {
          // Adding -force is subtracting force, bit for bit: the sums are those of one thread.
          sink.add(body_i[slot], force, torque_i);
          if (two_bodies) sink.add(body_j[slot], -force, torque_j);
        }
      }
    }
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
                        long begin, long end, double& largest, ContactSink sink) {
  const double dt = m.settings.time_step;
  LaneBatch batch;
  batch.sink = sink;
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
      const auto [bi, bj] = pairs.bodies[p];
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
      if (batch.count == LaneBatch::kSize) batch.flush(m.particle_pair, dt, pairs.out, pairs.history, true);
      largest = std::max(largest, overlap);
    }
  }
  batch.flush(m.particle_pair, dt, pairs.out, pairs.history, true);
}

void sphereWallForces(const Model& m, const Bodies& bodies, const Spheres& spheres, WallContacts& contacts,
                      const Walls& walls, long begin, long end, double& largest, ContactSink sink) {
  const double dt = m.settings.time_step;
  LaneBatch batch;
  batch.sink = sink;
  const bool one_radius = spheres.min_radius == spheres.max_radius;  // as in sphereSphereForces
  for (long c = begin; c < end; ++c) {
    const int i = contacts.sphere[c], wall = contacts.wall[c];
    const double r = one_radius ? spheres.min_radius : spheres.radius[i];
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
    const int b = contacts.body[c];
    const Vec3 point = spheres.pos[i] + (r - 0.5 * overlap) * normal;
    const Vec3 arm = point - bodies.x[b];
    const int l = batch.count++;
    batch.lanes(l).set(l & 3, normal, overlap, r, 1.0 / bodies.inv_mass[b], walls.velocity[wall] - bodies.v[b] - bodies.w[b].cross(arm),
                bodies.w[b], contacts.history[c], m.wall_pair.damping_per_pair ? contacts.damping[c] : 1.0);
    batch.index[l] = c;
    batch.body_i[l] = b;
    batch.body_j[l] = -1;  // no second body
    batch.arm_i[l] = arm;
    batch.overlap[l] = overlap;
    if (batch.count == LaneBatch::kSize) batch.flush(m.wall_pair, dt, contacts.out, contacts.history, false);
    largest = std::max(largest, overlap);
  }
  batch.flush(m.wall_pair, dt, contacts.out, contacts.history, false);
}

// Member u's mixed bodies: their sums from the shares every member listed for u, pairs before walls and members
// in turn, which is the order one thread adds them in (the sums of its bodies were zeroed before the laws).
void sumBodies(Bodies& bodies, const PairContacts& pairs, const WallContacts& wall_contacts, int members, int u) {
  for (const std::vector<ContactShares>* shares : {&pairs.shares, &wall_contacts.shares})
    for (int t = 0; t < members; ++t)
      for (const BodyShare& share : (*shares)[t].to[u]) {
        bodies.F_contact[share.body] += share.force;
        bodies.T[share.body] += share.torque;
      }
}

// The members' shares of the bodies and contacts for the current lists: the bodies split where the pairs split
// evenly by count, each member's contacts those of its bodies, and the bodies that take terms from an earlier
// member's pairs marked (a pair's second body never comes before its first, so no later member's).
void shareByBody(const PairContacts& pairs, const WallContacts& wall_contacts, int n, int members, MemberShares& split) {
  const long pair_count = static_cast<long>(pairs.size()), wall_count = static_cast<long>(wall_contacts.size());
  split.members = members;
  split.body_start.assign(members + 1, n);
  split.pair_start.assign(members + 1, pair_count);
  split.wall_start.assign(members + 1, wall_count);
  split.body_start[0] = 0;
  split.pair_start[0] = 0;
  split.wall_start[0] = 0;
  for (int t = 1; t < members; ++t) {
    const long even = shareBegin(pair_count, t, members);
    const int body = pair_count > 0 ? pairs.bodies[even][0] : static_cast<int>(shareBegin(n, t, members));
    split.body_start[t] = std::max(split.body_start[t - 1], body);
    const int from = split.body_start[t];
    split.pair_start[t] = std::partition_point(pairs.bodies.begin(), pairs.bodies.end(),
                                               [from](const std::array<int, 2>& b) { return b[0] < from; }) -
                          pairs.bodies.begin();
    split.wall_start[t] = std::partition_point(wall_contacts.body.begin(), wall_contacts.body.end(),
                                               [from](int b) { return b < from; }) -
                          wall_contacts.body.begin();
  }
  split.owner.resize(n);
  for (int t = 0; t < members; ++t)
    for (int b = split.body_start[t]; b < split.body_start[t + 1]; ++b) split.owner[b] = t;
  split.mixed.assign(n, 0);
  for (int t = 0; t + 1 < members; ++t)
    for (long p = split.pair_start[t]; p < split.pair_start[t + 1]; ++p)
      if (split.owner[pairs.bodies[p][1]] != t) split.mixed[pairs.bodies[p][1]] = 1;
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
    std::fill(bodies.F_contact.begin(), bodies.F_contact.end(), Vec3::Zero());
    std::fill(bodies.T.begin(), bodies.T.end(), Vec3::Zero());
    const ContactSink sums{bodies.F_contact.data(), bodies.T.data()};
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
  // One team for the whole stage: each member zeroes its bodies' sums and evaluates the laws of its pairs and
  // walls (no barrier between them), one barrier, then each member sums its mixed bodies from the lists, kicks
  // and checks its bodies.
  MemberShares& split = pairs.member_shares;
  if (split.members != members) shareByBody(pairs, wall_contacts, n, members, split);
  pairs.shares.resize(members);
  wall_contacts.shares.resize(members);
  forEachMember(team, members, [&](int t, int nt) {
    const int lo = split.body_start[t], hi = split.body_start[t + 1];
    for (int b = lo; b < hi; ++b) {
      bodies.F_contact[b].setZero();
      bodies.T[b].setZero();
    }
    double largest = 0;
    for (ContactShares* shares : {&pairs.shares[t], &wall_contacts.shares[t]}) {
      shares->to.resize(nt);
      for (std::vector<BodyShare>& list : shares->to) list.clear();
    }
    sphereSphereForces(m, bodies, spheres, pairs, split.pair_start[t], split.pair_start[t + 1], largest,
                       ContactSink{bodies.F_contact.data(), bodies.T.data(), &pairs.shares[t], &split, t});
    sphereWallForces(m, bodies, spheres, wall_contacts, walls, split.wall_start[t], split.wall_start[t + 1], largest,
                     ContactSink{bodies.F_contact.data(), bodies.T.data(), &wall_contacts.shares[t], &split, t});
    team->barrier();
    sumBodies(bodies, pairs, wall_contacts, nt, t);
    int bad = n;
    for (int b = lo; b < hi; ++b) {
      bodies.F[b] = bodies.F_contact[b] + m.settings.gravity / bodies.inv_mass[b];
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
