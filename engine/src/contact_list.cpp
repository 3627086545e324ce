// Verlet lists of element contacts: every sphere-sphere and sphere-wall pair whose gap is below the skin.
// The lists stay valid until some gap may have closed by the skin; the tangential history of each pair is
// carried into the new lists, keyed by the (sphere, sphere) or (sphere, wall) pair. The shared parts of a build
// run on the time step's team: OpenMP's threads would spin on after them, holding a core the team needs.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "simulation_state.hpp"

namespace cubepack {

namespace {

// Carry the history of pairs present in both lists (rows sorted by partner, so a merge per row).
void carryPairHistory(const PairList& old_pairs, const std::vector<Vec3>& old_history, const PairList& pairs,
                      std::vector<Vec3>& history, ThreadTeam* team) {
  const int rows = static_cast<int>(pairs.row_start.size()) - 1;
  const int old_rows = static_cast<int>(old_pairs.row_start.size()) - 1;
  const int common = std::min(rows, old_rows);
  history.assign(pairs.size(), Vec3::Zero());
  forEachMember(team, membersFor(team, rows >= kParallelItems), [&](int t, int nt) {
    for (int i = shareBegin(common, t, nt), end = shareBegin(common, t + 1, nt); i < end; ++i) {
      int a = old_pairs.row_start[i];
      const int a_end = old_pairs.row_start[i + 1];
      for (int b = pairs.row_start[i]; b < pairs.row_start[i + 1] && a < a_end; ++b) {
        while (a < a_end && old_pairs.partner[a] < pairs.partner[b]) ++a;
        if (a < a_end && old_pairs.partner[a] == pairs.partner[b]) history[b] = old_history[a];
      }
    }
  });
}

void buildWallCandidates(double skin, const Bodies& bodies, const Spheres& spheres, WallContacts& contacts,
                         const Walls& walls, ThreadTeam* team) {
  const int n = spheres.count(), wall_count = walls.count();
  std::vector<int> old_sphere, old_wall;
  std::vector<Vec3> old_history;
  old_sphere.swap(contacts.sphere);
  old_wall.swap(contacts.wall);
  old_history.swap(contacts.history);
  if (wall_count == 0) {
    contacts.body.clear();
    contacts.out.clear();
    contacts.touching.clear();
    return;
  }
  const std::vector<Vec3>& shift = walls.shift;  // moveWalls

  // Body by body: a wall's overlap grows by at most the distance moved, so no sphere of a body comes within the
  // skin of a wall that a sphere as large as all of them at the body's centre (the largest radius plus the
  // body's reach, with a margin for rounding) does not come within the skin of. Most bodies are far from
  // every wall, and their spheres are not tested.
  const int body_count = bodies.count();
  const int members = membersFor(team, n >= kParallelItems);
  std::vector<std::vector<int>> block(members);
  forEachMember(team, members, [&](int t, int nt) {
    std::vector<int> near_walls;
    for (int b = shareBegin(body_count, t, nt), end = shareBegin(body_count, t + 1, nt); b < end; ++b) {
      near_walls.clear();
      const double body_radius = (bodies.reach[b] + spheres.max_radius) * (1 + 1e-9) + 1e-12;
      for (int k = 0; k < wall_count; ++k) {
        Vec3 normal;
        if (-walls.geometry[k].overlap(shift[k], bodies.x[b], body_radius, normal) < skin) near_walls.push_back(k);
      }
      for (int i = bodies.sphere_begin[b]; i < bodies.sphere_begin[b + 1]; ++i)
        for (int k : near_walls) {
          Vec3 normal;
          const double gap = -walls.geometry[k].overlap(shift[k], spheres.pos[i], spheres.radius[i], normal);
          if (gap < skin) block[t].push_back(i * wall_count + k);
        }
    }
  });
  for (const auto& b : block)
    for (int code : b) {
      contacts.sphere.push_back(code / wall_count);
      contacts.wall.push_back(code % wall_count);
    }
  // Both lists are sorted by (sphere, wall): carry the history by a merge.
  contacts.history.assign(contacts.size(), Vec3::Zero());
  std::size_t a = 0;
  for (std::size_t c = 0; c < contacts.size() && a < old_sphere.size(); ++c) {
    const std::int64_t key = std::int64_t(contacts.sphere[c]) * wall_count + contacts.wall[c];
    while (a < old_sphere.size() && std::int64_t(old_sphere[a]) * wall_count + old_wall[a] < key) ++a;
    if (a < old_sphere.size() && std::int64_t(old_sphere[a]) * wall_count + old_wall[a] == key)
      contacts.history[c] = old_history[a];
  }
  prepareWallContacts(spheres, contacts);
}

}  // namespace

// As for pairs (preparePairs): a sphere's body is a load from anywhere in the sphere array.
void prepareWallContacts(const Spheres& spheres, WallContacts& contacts) {
  contacts.body.resize(contacts.size());
  for (std::size_t c = 0; c < contacts.size(); ++c) contacts.body[c] = spheres.body[contacts.sphere[c]];
  contacts.out.assign(contacts.size(), ContactOutput{});
  contacts.touching.assign(contacts.size(), 1);
}

// A sphere's body is a load from anywhere in the sphere array; the force stage reads each pair's in order.
void preparePairs(const Spheres& spheres, PairContacts& pairs) {
  const std::size_t n = pairs.size();
  pairs.bodies.resize(n);
  for (std::size_t p = 0; p < n; ++p) pairs.bodies[p] = {spheres.body[pairs.first[p]], spheres.body[pairs.list.partner[p]]};
  pairs.out.assign(n, ContactOutput{});  // nothing of the last lists' contacts is left to read
  pairs.touching.assign(n, 1);
  pairs.member_shares.members = 0;  // worked out again for these lists
}

// For each body, its contact entries in a fixed order (pairs by index, then walls): a counting sort.
void buildIncidence(Bodies& bodies, const Spheres& spheres, const PairContacts& pairs,
                    const WallContacts& wall_contacts) {
  const int n = bodies.count();
  std::vector<int>& start = bodies.incident_start;
  start.assign(n + 1, 0);
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    ++start[spheres.body[pairs.first[p]] + 1];
    ++start[spheres.body[pairs.list.partner[p]] + 1];
  }
  for (int sphere : wall_contacts.sphere) ++start[spheres.body[sphere] + 1];
  for (int b = 0; b < n; ++b) start[b + 1] += start[b];
  bodies.incident.resize(start[n]);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    bodies.incident[fill[spheres.body[pairs.first[p]]]++] = static_cast<int>(2 * p);
    bodies.incident[fill[spheres.body[pairs.list.partner[p]]]++] = static_cast<int>(2 * p + 1);
  }
  for (std::size_t c = 0; c < wall_contacts.size(); ++c)
    bodies.incident[fill[spheres.body[wall_contacts.sphere[c]]]++] = -1 - static_cast<int>(c);
}


bool listsNeedRebuild(const Spheres& spheres, const Walls& walls, double skin) {
  const SphereMotion& m = spheres.moved;
  // A sphere-sphere gap shrinks by at most |d_i - d_j|: by twice the largest sphere displacement, and by the
  // spread of the displacements. A sphere-wall gap shrinks by at most how far the sphere approaches the wall,
  // approach(d_i - d_wall): at most the sphere's displacement plus the wall's, and at most the largest
  // approach(d - d_wall) over the box that holds every d_i (a seminorm, so largest at a corner). Both bounds
  // grow with the box, so the bounds of the active-sphere step never allow less than the exact ones.
  double wall_moved = 0, wall_from_box = 0;
  for (int k = 0; k < walls.count(); ++k) {
    const WallGeometry& wall = walls.geometry[k];
    const Vec3 wall_shift = walls.shift[k] - walls.shift_at_build[k];
    wall_moved = std::max(wall_moved, wall.approach(wall_shift));
    if (!m.empty())
      for (int c = 0; c < 8; ++c) wall_from_box = std::max(wall_from_box, wall.approach(m.corner(c) - wall_shift));
  }
  const bool pairs_may_close = std::min(2 * m.largest, m.spread()) >= skin;
  const bool walls_may_close = walls.count() > 0 && std::min(m.largest + wall_moved, wall_from_box) >= skin;
  return pairs_may_close || walls_may_close;
}

namespace {

// Bodies that left the periodic cell come back in at the other side, with their spheres.
void wrapPeriodicBodies(const Periodicity& periodicity, Bodies& bodies, Spheres& spheres) {
  if (!periodicity.any()) return;
  const int n = bodies.count();
  for (int b = 0; b < n; ++b) {
    Vec3 shift = Vec3::Zero();
    for (int k = 0; k < 3; ++k)
      if (periodicity.periodic[k])
        shift[k] = -periodicity.length[k] * std::floor((bodies.x[b][k] - periodicity.lo[k]) / periodicity.length[k]);
    if (shift.isZero()) continue;
    bodies.x[b] += shift;
    for (int i = bodies.sphere_begin[b]; i < bodies.sphere_begin[b + 1]; ++i) spheres.pos[i] += shift;
  }
}

// The skin for the coming lists: wide enough that the fastest sphere needs about kStepsPerBuild steps to use
// it up, never below the base skin nor above the widest. A falling pour rebuilds far less often so; a dense
// bed keeps the base skin. Which pairs the lists hold never changes the forces, only the cost.
double adaptiveSkin(const Model& m, const ListSkin& skin, const Bodies& bodies) {
  constexpr double kStepsPerBuild = 20;
  const int n = bodies.count();
  double fastest = 0;
  for (int b = 0; b < n; ++b)
    fastest = std::max(fastest, bodies.v[b].norm() + bodies.w[b].norm() * m.shapes[bodies.shape[b]].bounding_radius);
  return std::clamp(2 * fastest * m.settings.time_step * kStepsPerBuild, skin.base, skin.widest);
}

}  // namespace

void rebuildContactLists(const Model& m, ListSkin& skin, Bodies& bodies, Spheres& spheres, PairContacts& pairs,
                         WallContacts& wall_contacts, Walls& walls, StepStats& stats, ThreadTeam* team) {
  wrapPeriodicBodies(m.periodicity, bodies, spheres);
  skin.length = adaptiveSkin(m, skin, bodies);
  PairList list;
  const ParallelRun on_team = [team](int members, const std::function<void(int)>& job) {
    forEachMember(team, members, [&](int t, int) { job(t); });
  };
  buildPairList(spheres.pos, spheres.radius, spheres.body, skin.length, team ? team->size() : 1, on_team, list,
                m.periodicity, &pairs.grid);
  std::vector<Vec3> history;
  carryPairHistory(pairs.list, pairs.history, list, history, team);
  pairs.list = std::move(list);
  pairs.history = std::move(history);
  pairs.first.resize(pairs.size());
  const int rows = spheres.count();
  for (int i = 0; i < rows; ++i)
    for (int p = pairs.list.row_start[i]; p < pairs.list.row_start[i + 1]; ++p) pairs.first[p] = i;
  preparePairs(spheres, pairs);

  buildWallCandidates(skin.length, bodies, spheres, wall_contacts, walls, team);
  buildIncidence(bodies, spheres, pairs, wall_contacts);

  spheres.pos_at_build = spheres.pos;
  spheres.moved = SphereMotion{};
  spheres.moved_exact = true;
  bodies.x_at_reference = bodies.x;
  bodies.q_at_reference = bodies.q;
  spheres.moved_at_reference = SphereMotion{};
  spheres.moved_at_reference.add(Vec3::Zero());  // every displacement is zero at the build
  findActiveSpheres(bodies, spheres, pairs, wall_contacts);
  spheres.bounds_known = true;
  walls.shift_at_build = walls.shift;
  ++stats.neighbor_rebuilds;
  stats.pair_count = static_cast<long>(pairs.size() + wall_contacts.size());
}

}  // namespace cubepack
