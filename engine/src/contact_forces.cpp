// Contact forces: the contact law on every candidate pair (each pair writes only its own output), then each
// body's sum of its touching contacts, always in the same order: pairs by index, then walls by index. On one
// thread the law's results are added into the sums as they come, which is that order; on several, each thread
// lists what each contact it evaluated adds to each of its two bodies, in a list for the thread that sums that
// body, and after a barrier each thread sums its own bodies from the lists meant for it, the threads' lists in
// turn. No two threads ever add into the same body, so the result does not depend on the thread count.
#include <algorithm>

#include "contact_kinematics_lanes.hpp"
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

// Touching contacts waiting for their kinematics and law, in groups of four lanes: what the scalar loop found
// of each (its indices, and a pair's separation or a wall contact's normal and overlap), each field in an
// array of its own, so that a group's four load as one vector. Evaluated when full: the kinematics of a group
// from gathers of the bodies' vectors (contact_kinematics_lanes.hpp), the law (contact_lanes.hpp), then each
// contact's output and history and its terms added into its bodies' sums, in the order of the contacts.
struct LaneBatch {
  static constexpr int kGroups = 8, kSize = 4 * kGroups;
  int count = 0;
  alignas(32) long index[kSize];  ///< pair or wall contact
  alignas(32) int sphere[kSize];  ///< sphere i
  alignas(32) int other[kSize];   ///< sphere j, or the wall
  alignas(32) int body_i[kSize], body_j[kSize];
  alignas(32) double geometry[4][kSize];  ///< a pair's d and |d|^2; a wall contact's normal and overlap
  alignas(32) double radius_i[kSize], radius_j[kSize];
  Lane4 largest = {0, 0, 0, 0};  ///< largest overlap of the pairs evaluated, lane by lane
  ContactSink sink;

  // The last group's unused slots as copies of its first, so that they gather valid data and compute
  // something finite; their results are not written.
  int pad() {
    const int groups = (count + 3) / 4, from = 4 * (groups - 1);
    for (int s = count; s < 4 * groups; ++s) {
      index[s] = index[from];
      sphere[s] = sphere[from];
      other[s] = other[from];
      body_i[s] = body_i[from];
      body_j[s] = body_j[from];
      for (double* field : geometry) field[s] = field[from];
      radius_i[s] = radius_i[from];
      radius_j[s] = radius_j[from];
    }
    return groups;
  }

  // Sphere-sphere contacts. Never inlined, like flushWalls: the one compiled copy serves every call.
  __attribute__((noinline)) void flushPairs(const PairParameters& law, double dt, const Bodies& bodies,
                                            const Spheres& spheres, PairContacts& pairs, const double* damping) {
    if (count == 0) return;
    const int groups = pad();
    for (int g = 0; g < groups; ++g) {
      const int s = 4 * g;
      // As the scalar kinematics: d / |d|, the overlap, the contact point, the arms from the bodies' centres
      // (across a periodic boundary sphere j's image sits at pos[i] + d), v_j + w_j x arm_j - v_i - w_i x arm_i.
      const Vec3Lanes d{load4(geometry[0] + s), load4(geometry[1] + s), load4(geometry[2] + s)};
      const Lane4 dist = sqrt4(load4(geometry[3] + s));
      const Lane4 ri = load4(radius_i + s), rj = load4(radius_j + s);
      const Vec3Lanes normal = d / dist;
      const Lane4 overlap = ri + rj - dist;
      const Vec3Lanes pos_i = gather(spheres.pos.data(), sphere + s), pos_j = gather(spheres.pos.data(), other + s);
      const Vec3Lanes point = pos_i + (ri - 0.5 * overlap) * normal;
      const Vec3Lanes arm_i = point - gather(bodies.x.data(), body_i + s);
      const Vec3Lanes arm_j = (pos_j - gather(bodies.x.data(), body_j + s)) + (point - pos_i - d);
      const Vec3Lanes v_i = gather(bodies.v.data(), body_i + s), v_j = gather(bodies.v.data(), body_j + s);
      const Vec3Lanes w_i = gather(bodies.w.data(), body_i + s), w_j = gather(bodies.w.data(), body_j + s);
      const Vec3Lanes v = v_j + cross(w_j, arm_j) - v_i - cross(w_i, arm_i), w = w_i - w_j;
      const Vec3Lanes t = gather(pairs.history.data(), index + s);
      ContactLanes k{normal.x, normal.y, normal.z, overlap, ri * rj / (ri + rj),
                     1.0 / (gather(bodies.inv_mass.data(), body_i + s) + gather(bodies.inv_mass.data(), body_j + s)),
                     v.x, v.y, v.z, w.x, w.y, w.z, t.x, t.y, t.z,
                     damping ? gather(damping, index + s) : Lane4{1, 1, 1, 1}};
      largest = select4(overlap, largest, largest < overlap);
      // One loop for each kind of sink: with the test inside it, the compiler merged the two ways of adding
      // into one slower for both.
      if (sink.shares)
        evaluateAndAdd<true, true>(s, k, arm_i, arm_j, law, dt, pairs.out, pairs.history);
      else
        evaluateAndAdd<true, false>(s, k, arm_i, arm_j, law, dt, pairs.out, pairs.history);
    }
    count = 0;
  }

  // Sphere-wall contacts: body i is the sphere's, the wall moves at its own velocity and has no body.
  __attribute__((noinline)) void flushWalls(const PairParameters& law, double dt, const Bodies& bodies,
                                            const Spheres& spheres, WallContacts& contacts, const Walls& walls,
                                            const double* damping) {
    if (count == 0) return;
    const int groups = pad();
    for (int g = 0; g < groups; ++g) {
      const int s = 4 * g;
      const Vec3Lanes normal{load4(geometry[0] + s), load4(geometry[1] + s), load4(geometry[2] + s)};
      const Lane4 overlap = load4(geometry[3] + s), r = load4(radius_i + s);
      const Vec3Lanes point = gather(spheres.pos.data(), sphere + s) + (r - 0.5 * overlap) * normal;
      const Vec3Lanes arm = point - gather(bodies.x.data(), body_i + s);
      const Vec3Lanes w = gather(bodies.w.data(), body_i + s);
      const Vec3Lanes v = gather(walls.velocity.data(), other + s) - gather(bodies.v.data(), body_i + s) - cross(w, arm);
      const Vec3Lanes t = gather(contacts.history.data(), index + s);
      ContactLanes k{normal.x, normal.y, normal.z, overlap, r, 1.0 / gather(bodies.inv_mass.data(), body_i + s),
                     v.x, v.y, v.z, w.x, w.y, w.z, t.x, t.y, t.z,
                     damping ? gather(damping, index + s) : Lane4{1, 1, 1, 1}};
      if (sink.shares)
        evaluateAndAdd<false, true>(s, k, arm, arm, law, dt, contacts.out, contacts.history);
      else
        evaluateAndAdd<false, false>(s, k, arm, arm, law, dt, contacts.out, contacts.history);
    }
    count = 0;
  }

  // The law on the group of slots s..s+3, then each of its contacts' output, history and terms in turn.
  template <bool kTwoBodies, bool kSeveralThreads>
  [[gnu::always_inline]] void evaluateAndAdd(int s, ContactLanes& k, const Vec3Lanes& arm_i, const Vec3Lanes& arm_j,
                                             const PairParameters& law, double dt, std::vector<ContactOutput>& out,
                                             std::vector<Vec3>& history) {
    ContactLanesOut f;
    evaluateContactLanes(k, law, dt, f);
    const Vec3Lanes force{f.fx, f.fy, f.fz}, rolling{f.mx, f.my, f.mz};
    Lane4 output[4];  // each contact's ContactOutput: force_i, overlap
    transpose(f.fx, f.fy, f.fz, k.overlap, output);
    const Vec3Rows forces = rows(force), histories = rows({k.tx, k.ty, k.tz});
    const Vec3Rows torques_i = rows(cross(arm_i, force) + rolling);
    const Vec3Rows torques_j = kTwoBodies ? rows(-cross(arm_j, force) - rolling) : Vec3Rows{};
    const int lanes = std::min(4, count - s);
    for (int l = 0; l < 4; ++l) {
      if (l == lanes) break;
      const long c = index[s + l];
      const int bi = body_i[s + l], bj = body_j[s + l];
      store4(out[c].force_i.data(), output[l]);
      storeTo(history[c], histories.xy[l], histories.z[l]);
      if constexpr (!kSeveralThreads) {
        addTo(sink.force[bi], forces.xy[l], forces.z[l]);
        addTo(sink.torque[bi], torques_i.xy[l], torques_i.z[l]);
        if constexpr (kTwoBodies) {
          subtractFrom(sink.force[bj], forces.xy[l], forces.z[l]);
          addTo(sink.torque[bj], torques_j.xy[l], torques_j.z[l]);
        }
      } else {
        const Vec3 force_l(f.fx[l], f.fy[l], f.fz[l]);
        // Adding -force is subtracting force, bit for bit: the sums are those of one thread.
        sink.add(bi, force_l, Vec3(torques_i.xy[l][0], torques_i.xy[l][1], torques_i.z[l]));
        if constexpr (kTwoBodies) sink.add(bj, -force_l, Vec3(torques_j.xy[l][0], torques_j.xy[l][1], torques_j.z[l]));
      }
    }
  }
};

static_assert(sizeof(ContactOutput) == 4 * sizeof(double), "a contact's output is stored as one row of four");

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
  const double* damping = m.particle_pair.damping_per_pair ? pairs.damping.data() : nullptr;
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
      const int l = batch.count++;
      batch.index[l] = p;
      batch.sphere[l] = i;
      batch.other[l] = j;
      batch.body_i[l] = pairs.bodies[p][0];
      batch.body_j[l] = pairs.bodies[p][1];
      batch.geometry[0][l] = d.x();
      batch.geometry[1][l] = d.y();
      batch.geometry[2][l] = d.z();
      batch.geometry[3][l] = dist2;
      batch.radius_i[l] = ri;
      batch.radius_j[l] = rj;
      if (batch.count == LaneBatch::kSize) batch.flushPairs(m.particle_pair, dt, bodies, spheres, pairs, damping);
    }
  }
  batch.flushPairs(m.particle_pair, dt, bodies, spheres, pairs, damping);
  for (int l = 0; l < 4; ++l) largest = std::max(largest, batch.largest[l]);
}

void sphereWallForces(const Model& m, const Bodies& bodies, const Spheres& spheres, WallContacts& contacts,
                      const Walls& walls, long begin, long end, double& largest, ContactSink sink) {
  const double dt = m.settings.time_step;
  LaneBatch batch;
  batch.sink = sink;
  const bool one_radius = spheres.min_radius == spheres.max_radius;  // as in sphereSphereForces
  const double* damping = m.wall_pair.damping_per_pair ? contacts.damping.data() : nullptr;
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
    const int l = batch.count++;
    batch.index[l] = c;
    batch.sphere[l] = i;
    batch.other[l] = wall;
    batch.body_i[l] = contacts.body[c];
    batch.body_j[l] = -1;  // no second body
    batch.geometry[0][l] = normal.x();
    batch.geometry[1][l] = normal.y();
    batch.geometry[2][l] = normal.z();
    batch.geometry[3][l] = overlap;
    batch.radius_i[l] = r;
    batch.radius_j[l] = 0;
    if (batch.count == LaneBatch::kSize) batch.flushWalls(m.wall_pair, dt, bodies, spheres, contacts, walls, damping);
    largest = std::max(largest, overlap);
  }
  batch.flushWalls(m.wall_pair, dt, bodies, spheres, contacts, walls, damping);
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
