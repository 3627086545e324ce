// Contact forces: the contact law on every candidate pair (each pair writes only its own output), then each
// body's sum of its touching contacts, always in the same order: pairs by index, then walls by index. On one
// thread the law's results are added into the sums as they come, which is that order; on several, each thread
// lists what each contact it evaluated adds to each of its two bodies, in a list for the thread that sums that
// body, and after a barrier each thread sums its own bodies from the lists meant for it, the threads' lists in
// turn. No two threads ever add into the same body, so the result does not depend on the thread count.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "lane4x2.hpp"
#include "vec3_lanes.hpp"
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

// The effective radius and mass that every contact shares when the element spheres have one radius and the
// bodies one mass (the bench's beds, most jobs): then taken once for a batch instead of a division each for
// every group of four; the same operations on the same numbers, so the same bits.
struct OnePairKind {
  bool radius = false, mass = false;
  double R_bar = 0, m_bar = 0;  ///< of a sphere pair
  double wall_m_bar = 0;        ///< of a sphere-wall contact

  OnePairKind(const Bodies& bodies, const Spheres& spheres) {
    const double r = spheres.min_radius, inv_mass = bodies.inv_mass.empty() ? 0 : bodies.inv_mass[0];
    radius = spheres.min_radius == spheres.max_radius;
    mass = !bodies.inv_mass.empty();
    for (const double b : bodies.inv_mass) mass &= b == inv_mass;
    R_bar = r * r / (r + r);
    m_bar = 1.0 / (inv_mass + inv_mass);
    wall_m_bar = 1.0 / inv_mass;
  }
};

// Touching contacts waiting for their kinematics and law, in groups of four lanes: their indices, and a pair's
// separation or a wall contact's normal and overlap, each field in an array of its own, so that a group's
// four load as one vector. Evaluated when full: the kinematics of a group from gathers of the bodies' vectors
// (vec3_lanes.hpp), the law (contact_lanes.hpp), then each contact's output and history and its
// terms added into its bodies' sums, in the order of the contacts.
template <int kSize>
struct LaneBatch {
  static_assert(kSize % 4 == 0);
  static constexpr int kCapacity = kSize;
  int count = 0;
  alignas(32) long index[kSize];          ///< pair or wall contact
  alignas(32) double geometry[4][kSize];  ///< a periodic pair's d and |d|^2; a wall contact's normal and overlap
  ContactSink sink;

  // The last group's unused slots as copies of its first, so that they gather valid data and compute
  // something finite; their results are not written; with kGroups = 2 a whole group of copies too, when the
  // count of groups is odd. Returns the number of groups.
  template <int kGroups = 1>
  int pad() {
    const int groups = kGroups * ((count + 4 * kGroups - 1) / (4 * kGroups)), from = 4 * ((count + 3) / 4 - 1);
    for (int s = count; s < 4 * groups; ++s) {
      index[s] = index[from];
      for (double* field : geometry) field[s] = field[from];
    }
    return groups;
  }

  // The law on the group of slots s..s+3, then each of its contacts' output, history and terms in turn.
  template <bool kTwoBodies, bool kSeveralThreads>
  [[gnu::always_inline]] void evaluateAndAdd(int s, ContactLanes& k, const Vec3Lanes& arm_i, const Vec3Lanes& arm_j,
                                             const int (&body_i)[4], const int (&body_j)[4],
                                             const LanesLaw& law, double dt, std::vector<ContactOutput>& out,
                                             std::vector<Vec3>& history) {
    ContactLanesOut f;
    evaluateContactLanes(k, law, dt, f);
    add<kTwoBodies, kSeveralThreads>(s, k, f, arm_i, arm_j, body_i, body_j, out, history);
  }

  // The group of slots s..s+3 after its law: each of its contacts' output, history and terms in turn.
  template <bool kTwoBodies, bool kSeveralThreads>
  [[gnu::always_inline]] void add(int s, const ContactLanes& k, const ContactLanesOut& f, const Vec3Lanes& arm_i,
                                  const Vec3Lanes& arm_j, const int (&body_i)[4], const int (&body_j)[4],
                                  std::vector<ContactOutput>& out, std::vector<Vec3>& history) {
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
      const int bi = body_i[l], bj = body_j[l];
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

// The touching pairs of one chunk of candidates (touchingPairs). Each one's spheres and bodies are read back
// from the pair's index here rather than noted by the filter, which would write them for every candidate.
struct PairBatch : LaneBatch<512> {
  Lane4 largest = {0, 0, 0, 0};  ///< largest overlap of the pairs evaluated, lane by lane

  // The kinematics of the group of slots s..s+3 (and its bodies, and the arms its torques take).
  template <bool kPeriodic>
  [[gnu::always_inline]] void kinematics(int s, const Bodies& bodies, const Spheres& spheres, const PairContacts& pairs,
                                         const double* damping, const OnePairKind& one, Lane4 r, Lane4 one_R_bar,
                                         Lane4 one_m_bar, ContactLanes& k, Vec3Lanes& arm_i, Vec3Lanes& arm_j,
                                         int (&body_i)[4], int (&body_j)[4]) {
    const long* c = index + s;
    const int sphere_i[4] = {pairs.first[c[0]], pairs.first[c[1]], pairs.first[c[2]], pairs.first[c[3]]};
    const int sphere_j[4] = {pairs.list.partner[c[0]], pairs.list.partner[c[1]], pairs.list.partner[c[2]],
                             pairs.list.partner[c[3]]};
    for (int l = 0; l < 4; ++l) {
      body_i[l] = pairs.bodies[c[l]][0];
      body_j[l] = pairs.bodies[c[l]][1];
    }
    // As the scalar kinematics: d / |d|, the overlap, the contact point, the arms from the bodies' centres
    // (across a periodic boundary sphere j's image sits at pos[i] + d), v_j + w_j x arm_j - v_i - w_i x arm_i.
    const Vec3Lanes pos_i = gather(spheres.pos.data(), sphere_i), pos_j = gather(spheres.pos.data(), sphere_j);
    Vec3Lanes d;
    Lane4 dist2;
    if constexpr (kPeriodic) {
      d = {load4(geometry[0] + s), load4(geometry[1] + s), load4(geometry[2] + s)};
      dist2 = load4(geometry[3] + s);
    } else {
      d = pos_j - pos_i;
      dist2 = d.x * d.x + d.y * d.y + d.z * d.z;
    }
    const Lane4 dist = sqrt4(dist2);
    const Lane4 ri = one.radius ? r : gather(spheres.radius.data(), sphere_i);
    const Lane4 rj = one.radius ? r : gather(spheres.radius.data(), sphere_j);
    const Vec3Lanes normal = d / dist;
    const Lane4 overlap = ri + rj - dist;
    const Vec3Lanes point = pos_i + (ri - 0.5 * overlap) * normal;
    arm_i = point - gather(bodies.x.data(), body_i);
    arm_j = (pos_j - gather(bodies.x.data(), body_j)) + (point - pos_i - d);
    const Vec3Lanes v_i = gather(bodies.v.data(), body_i), v_j = gather(bodies.v.data(), body_j);
    const Vec3Lanes w_i = gather(bodies.w.data(), body_i), w_j = gather(bodies.w.data(), body_j);
    const Vec3Lanes v = v_j + cross(w_j, arm_j) - v_i - cross(w_i, arm_i), w = w_i - w_j;
    const Vec3Lanes t = gather(pairs.history.data(), c);
    Lane4 R_bar = one_R_bar, m_bar = one_m_bar;
    if (!one.radius) R_bar = ri * rj / (ri + rj);
    if (!one.mass) m_bar = 1.0 / (gather(bodies.inv_mass.data(), body_i) + gather(bodies.inv_mass.data(), body_j));
    k = {normal.x, normal.y, normal.z, overlap, R_bar, m_bar, v.x, v.y, v.z, w.x, w.y, w.z, t.x, t.y, t.z,
         damping ? gather(damping, c) : Lane4{1, 1, 1, 1}};
    largest = select4(overlap, largest, largest < overlap);
  }

  // Never inlined, like WallBatch::flush: the one compiled copy serves every call. With kPeriodic the pairs'
  // separations (minimum images) were stored by touchingPairs; without, d = pos_j - pos_i is taken again here
  // from the centres the kinematics gather anyway.
  template <bool kPeriodic>
  __attribute__((noinline)) void flush(const PairParameters& parameters, double dt, const Bodies& bodies,
                                       const Spheres& spheres, PairContacts& pairs, const double* damping,
                                       const OnePairKind& one) {
    if (count == 0) return;
    const int groups = pad<2>();
    const LanesLaw law(parameters);
    const Lane4 r = Lane4{0, 0, 0, 0} + spheres.min_radius;
    const Lane4 one_R_bar = Lane4{0, 0, 0, 0} + one.R_bar, one_m_bar = Lane4{0, 0, 0, 0} + one.m_bar;
    for (int g = 0; g < groups; g += 2) {
      // Two groups' kinematics, their laws side by side in eight lanes, then each group's results in turn.
      ContactLanes k[2];
      Vec3Lanes arm_i[2], arm_j[2];
      int body_i[2][4], body_j[2][4];
      for (int h = 0; h < 2; ++h)
        kinematics<kPeriodic>(4 * (g + h), bodies, spheres, pairs, damping, one, r, one_R_bar, one_m_bar, k[h],
                              arm_i[h], arm_j[h], body_i[h], body_j[h]);
      ContactLanesOf<Lane4x2> both = sideBySide(k[0], k[1]);
      ContactLanesOutOf<Lane4x2> f_both;
      evaluateContactLanes(both, law, dt, f_both);
      ContactLanesOut f[2];
      histories(both, k[0], k[1]);
      halves(f_both, f[0], f[1]);
      for (int h = 0; h < 2; ++h) {
        const int s = 4 * (g + h);
        if (s >= count) break;  // a group of copies
        // One loop for each kind of sink: with the test inside it, the compiler merged the two ways of adding
        // into one slower for both.
        if (sink.shares)
          add<true, true>(s, k[h], f[h], arm_i[h], arm_j[h], body_i[h], body_j[h], pairs.out, pairs.history);
        else
          add<true, false>(s, k[h], f[h], arm_i[h], arm_j[h], body_i[h], body_j[h], pairs.out, pairs.history);
      }
    }
    count = 0;
  }
};

// Sphere-wall contacts: body i is the sphere's, the wall moves at its own velocity and has no body.
struct WallBatch : LaneBatch<32> {
  alignas(32) int sphere[32], wall[32], body[32];
  alignas(32) double radius[32];

  __attribute__((noinline)) void flush(const PairParameters& parameters, double dt, const Bodies& bodies,
                                       const Spheres& spheres, WallContacts& contacts, const Walls& walls,
                                       const double* damping, const OnePairKind& one) {
    if (count == 0) return;
    const int groups = pad(), from = 4 * (groups - 1);
    const LanesLaw law(parameters);
    const Lane4 one_m_bar = Lane4{0, 0, 0, 0} + one.wall_m_bar;
    for (int s = count; s < 4 * groups; ++s) {
      sphere[s] = sphere[from];
      wall[s] = wall[from];
      body[s] = body[from];
      radius[s] = radius[from];
    }
    for (int g = 0; g < groups; ++g) {
      const int s = 4 * g;
      const int b[4] = {body[s], body[s + 1], body[s + 2], body[s + 3]};
      const Vec3Lanes normal{load4(geometry[0] + s), load4(geometry[1] + s), load4(geometry[2] + s)};
      const Lane4 overlap = load4(geometry[3] + s), r = load4(radius + s);
      const Vec3Lanes point = gather(spheres.pos.data(), sphere + s) + (r - 0.5 * overlap) * normal;
      const Vec3Lanes arm = point - gather(bodies.x.data(), b);
      const Vec3Lanes w = gather(bodies.w.data(), b);
      const Vec3Lanes v = gather(walls.velocity.data(), wall + s) - gather(bodies.v.data(), b) - cross(w, arm);
      const Vec3Lanes t = gather(contacts.history.data(), index + s);
      Lane4 m_bar = one_m_bar;
      if (!one.mass) m_bar = 1.0 / gather(bodies.inv_mass.data(), b);
      ContactLanes k{normal.x, normal.y, normal.z, overlap, r, m_bar, v.x, v.y, v.z, w.x, w.y, w.z, t.x, t.y, t.z,
                     damping ? gather(damping, index + s) : Lane4{1, 1, 1, 1}};
      if (sink.shares)
        evaluateAndAdd<false, true>(s, k, arm, arm, b, b, law, dt, contacts.out, contacts.history);
      else
        evaluateAndAdd<false, false>(s, k, arm, arm, b, b, law, dt, contacts.out, contacts.history);
    }
    count = 0;
  }
};

static_assert(sizeof(ContactOutput) == 4 * sizeof(double), "a contact's output is stored as one row of four");

#ifdef __AVX2__
// For each mask of four lanes: the lanes it holds, in order, and its bits as four bytes of 0 or 1 (as the
// flags of PairContacts::touching lie in memory, lane 0 first).
struct LaneMasks {
  long long lanes[16][4];
  std::uint32_t bytes[16];
};
constexpr LaneMasks kLaneMasks = [] {
  LaneMasks t{};
  for (int m = 0; m < 16; ++m)
    for (int l = 0, k = 0; l < 4; ++l)
      if ((m >> l) & 1) {
        t.lanes[m][k++] = l;
        t.bytes[m] |= std::uint32_t{1} << (8 * l);
      }
  return t;
}();
#endif

// The touching pairs of [begin, end), those with |d|^2 < (r_i + r_j)^2, into the batch in order (with
// kPeriodic their separations d, the minimum images, and |d|^2 too); a pair that touched at the last step and
// is apart now ends its history. Without a branch per pair: most candidates are apart, and which ones is no
// pattern a branch predictor can learn. With kOneRadius every sphere has radius `one_radius`, and the radii
// are not read: loads of a partner's data are what the search waits for, in no order the cache can foresee.
template <bool kPeriodic, bool kOneRadius>
void touchingPairs(const Periodicity& periodicity, const Spheres& spheres, PairContacts& pairs, long begin, long end,
                   double one_radius, PairBatch& batch) {
  const int* first = pairs.first.data();
  const int* partner = pairs.list.partner.data();
  unsigned char* touching = pairs.touching.data();
  const double* radius = spheres.radius.data();
  const Vec3* pos = spheres.pos.data();
  int n = batch.count;
  // A separation that is not a number counts as touching for a pair that touched, as it always has (the step
  // then stops at its finite check).
  const auto note = [&](long p, bool near, bool not_a_number) {
    const bool was = touching[p] != 0;
    const bool touches = near | (was & not_a_number);
    batch.index[n] = p;
    if (was & !touches) [[unlikely]]
      pairs.history[p].setZero();
    touching[p] = touches;
    n += touches;
  };
  long p = begin;
#ifdef __AVX2__
  // Four candidates at a time: the same operations per pair in lanes; the four noted at once, their flags as
  // bit masks, the touching ones' indices written by a table of which lanes each mask holds (four stores
  // from n on, of which the ones past the touching are overwritten later: n + 3 < 4 + p - begin <= kSize).
  if constexpr (!kPeriodic) {
    const Lane4 one_reach = Lane4{0, 0, 0, 0} + (one_radius + one_radius);
    for (; p + 4 <= end; p += 4) {
      const Vec3Lanes d = gather(pos, partner + p) - gather(pos, first + p);
      const Lane4 reach = kOneRadius ? one_reach : gather(radius, first + p) + gather(radius, partner + p);
      const Lane4 dist2 = d.x * d.x + d.y * d.y + d.z * d.z;
      const int near = _mm256_movemask_pd(reinterpret_cast<__m256d>(dist2 < reach * reach));
      const int not_a_number = _mm256_movemask_pd(reinterpret_cast<__m256d>(dist2 != dist2));
      std::uint32_t flags;
      std::memcpy(&flags, touching + p, sizeof flags);
      const int was =
          ~_mm_movemask_epi8(_mm_cmpeq_epi8(_mm_cvtsi32_si128(static_cast<int>(flags)), _mm_setzero_si128())) & 0xf;
      const int touches = near | (was & not_a_number);
      if (const int separated = was & ~touches) [[unlikely]]
        for (int l = 0; l < 4; ++l)
          if ((separated >> l) & 1) pairs.history[p + l].setZero();
      std::memcpy(touching + p, &kLaneMasks.bytes[touches], sizeof flags);
      const __m256i lanes = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(kLaneMasks.lanes[touches]));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(batch.index + n), _mm256_add_epi64(_mm256_set1_epi64x(p), lanes));
      n += __builtin_popcount(touches);
    }
  }
#endif
  for (; p < end; ++p) {
    const int i = first[p], j = partner[p];
    Vec3 d = pos[j] - pos[i];
    if constexpr (kPeriodic) d = periodicity.minimumImage(d);
    const double reach = kOneRadius ? one_radius + one_radius : radius[i] + radius[j];
    const double dist2 = d.x() * d.x() + d.y() * d.y() + d.z() * d.z();
    if constexpr (kPeriodic) {
      batch.geometry[0][n] = d.x();
      batch.geometry[1][n] = d.y();
      batch.geometry[2][n] = d.z();
      batch.geometry[3][n] = dist2;
    }
    note(p, dist2 < reach * reach, std::isnan(dist2));
  }
  batch.count = n;
}

// Called by every member of the team with its share of the pairs; `largest` is the member's own.
void sphereSphereForces(const Model& m, const Bodies& bodies, const Spheres& spheres, PairContacts& pairs,
                        long begin, long end, const OnePairKind& one, double& largest, ContactSink sink) {
  const double dt = m.settings.time_step;
  PairBatch batch;
  batch.sink = sink;
  const double r = spheres.min_radius;
  const double* damping = m.particle_pair.damping_per_pair ? pairs.damping.data() : nullptr;
  auto chunks = [&]<bool kPeriodic>() {
    for (long chunk = begin; chunk < end; chunk += PairBatch::kCapacity) {
      const long chunk_end = std::min<long>(end, chunk + PairBatch::kCapacity);
      if (one.radius)
        touchingPairs<kPeriodic, true>(m.periodicity, spheres, pairs, chunk, chunk_end, r, batch);
      else
        touchingPairs<kPeriodic, false>(m.periodicity, spheres, pairs, chunk, chunk_end, r, batch);
      batch.template flush<kPeriodic>(m.particle_pair, dt, bodies, spheres, pairs, damping, one);
    }
  };
  if (m.periodicity.any())
    chunks.template operator()<true>();
  else
    chunks.template operator()<false>();
  for (int l = 0; l < 4; ++l) largest = std::max(largest, batch.largest[l]);
}

void sphereWallForces(const Model& m, const Bodies& bodies, const Spheres& spheres, WallContacts& contacts,
                      const Walls& walls, long begin, long end, const OnePairKind& one, double& largest,
                      ContactSink sink) {
  const double dt = m.settings.time_step;
  WallBatch batch;
  batch.sink = sink;
  const double* damping = m.wall_pair.damping_per_pair ? contacts.damping.data() : nullptr;
  for (long c = begin; c < end; ++c) {
    const int i = contacts.sphere[c], wall = contacts.wall[c];
    const double r = one.radius ? spheres.min_radius : spheres.radius[i];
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
    batch.wall[l] = wall;
    batch.body[l] = contacts.body[c];
    batch.geometry[0][l] = normal.x();
    batch.geometry[1][l] = normal.y();
    batch.geometry[2][l] = normal.z();
    batch.geometry[3][l] = overlap;
    batch.radius[l] = r;
    if (batch.count == WallBatch::kCapacity) batch.flush(m.wall_pair, dt, bodies, spheres, contacts, walls, damping, one);
    largest = std::max(largest, overlap);
  }
  batch.flush(m.wall_pair, dt, bodies, spheres, contacts, walls, damping, one);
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
  const OnePairKind one(bodies, spheres);
  if (m.particle_pair.damping_per_pair || m.wall_pair.damping_per_pair)
    pairDampingShares(m, bodies, spheres, pairs, wall_contacts, walls, team);
  if (members == 1) {
    std::fill(bodies.F_contact.begin(), bodies.F_contact.end(), Vec3::Zero());
    std::fill(bodies.T.begin(), bodies.T.end(), Vec3::Zero());
    const ContactSink sums{bodies.F_contact.data(), bodies.T.data()};
    double largest = 0;
    sphereSphereForces(m, bodies, spheres, pairs, 0, pair_count, one, largest, sums);
    sphereWallForces(m, bodies, spheres, wall_contacts, walls, 0, wall_count, one, largest, sums);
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
    sphereSphereForces(m, bodies, spheres, pairs, split.pair_start[t], split.pair_start[t + 1], one, largest,
                       ContactSink{bodies.F_contact.data(), bodies.T.data(), &pairs.shares[t], &split, t});
    sphereWallForces(m, bodies, spheres, wall_contacts, walls, split.wall_start[t], split.wall_start[t + 1], one,
                     largest, ContactSink{bodies.F_contact.data(), bodies.T.data(), &wall_contacts.shares[t], &split, t});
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
