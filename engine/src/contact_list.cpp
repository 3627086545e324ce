// Verlet lists of element contacts: every sphere-sphere and sphere-wall pair whose gap is below the skin.
// The lists stay valid until some gap may have closed by the skin; the tangential history of each pair is
// carried into the new lists, keyed by the (sphere, sphere) or (sphere, wall) pair.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "simulation_state.hpp"

namespace cubepack {

namespace {

// Carry the history of pairs present in both lists (rows sorted by partner, so a merge per row).
void carryPairHistory(const PairList& old_pairs, const std::vector<Vec3>& old_history, const PairList& pairs,
                      std::vector<Vec3>& history, int threads) {
  const int rows = static_cast<int>(pairs.row_start.size()) - 1;
  const int old_rows = static_cast<int>(old_pairs.row_start.size()) - 1;
  history.assign(pairs.size(), Vec3::Zero());
#pragma omp parallel for num_threads(threads) schedule(static) if (rows >= kParallelItems)
  for (int i = 0; i < std::min(rows, old_rows); ++i) {
    int a = old_pairs.row_start[i];
    const int a_end = old_pairs.row_start[i + 1];
    for (int b = pairs.row_start[i]; b < pairs.row_start[i + 1] && a < a_end; ++b) {
      while (a < a_end && old_pairs.partner[a] < pairs.partner[b]) ++a;
      if (a < a_end && old_pairs.partner[a] == pairs.partner[b]) history[b] = old_history[a];
    }
  }
}

void buildWallCandidates(Simulation::State& s) {
  const int n = s.sphereCount(), walls = static_cast<int>(s.walls.size());
  std::vector<int> old_sphere, old_wall;
  std::vector<Vec3> old_history;
  old_sphere.swap(s.wc_sphere);
  old_wall.swap(s.wc_wall);
  old_history.swap(s.wc_history);
  if (walls == 0) {
    s.wc_out.clear();
    return;
  }
  const std::vector<Vec3>& shift = s.wall_shift_now;  // moveWalls

  const int nt = n >= kParallelItems ? s.threads : 1;
  std::vector<std::vector<int>> block(nt);
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    const int begin = static_cast<int>(std::int64_t(n) * t / nt), end = static_cast<int>(std::int64_t(n) * (t + 1) / nt);
    for (int i = begin; i < end; ++i)
      for (int k = 0; k < walls; ++k) {
        Vec3 normal;
        const double gap = -s.walls[k].overlap(shift[k], s.s_pos[i], s.s_radius[i], normal);
        if (gap < s.skin_length) block[t].push_back(i * walls + k);
      }
  }
  for (const auto& b : block)
    for (int code : b) {
      s.wc_sphere.push_back(code / walls);
      s.wc_wall.push_back(code % walls);
    }
  // Both lists are sorted by (sphere, wall): carry the history by a merge.
  s.wc_history.assign(s.wc_sphere.size(), Vec3::Zero());
  std::size_t a = 0;
  for (std::size_t c = 0; c < s.wc_sphere.size() && a < old_sphere.size(); ++c) {
    const std::int64_t key = std::int64_t(s.wc_sphere[c]) * walls + s.wc_wall[c];
    while (a < old_sphere.size() && std::int64_t(old_sphere[a]) * walls + old_wall[a] < key) ++a;
    if (a < old_sphere.size() && std::int64_t(old_sphere[a]) * walls + old_wall[a] == key) s.wc_history[c] = old_history[a];
  }
  s.wc_out.assign(s.wc_sphere.size(), ContactOutput{});
}

}  // namespace

// For each body, its contact entries in a fixed order (pairs by index, then walls): a counting sort.
void buildIncidence(Simulation::State& s) {
  const int bodies = s.bodyCount();
  s.incident_start.assign(bodies + 1, 0);
  for (std::size_t p = 0; p < s.pairs.size(); ++p) {
    ++s.incident_start[s.s_body[s.pair_i[p]] + 1];
    ++s.incident_start[s.s_body[s.pairs.partner[p]] + 1];
  }
  for (int sphere : s.wc_sphere) ++s.incident_start[s.s_body[sphere] + 1];
  for (int b = 0; b < bodies; ++b) s.incident_start[b + 1] += s.incident_start[b];
  s.incident.resize(s.incident_start[bodies]);
  std::vector<int> fill(s.incident_start.begin(), s.incident_start.end() - 1);
  for (std::size_t p = 0; p < s.pairs.size(); ++p) {
    s.incident[fill[s.s_body[s.pair_i[p]]]++] = static_cast<int>(2 * p);
    s.incident[fill[s.s_body[s.pairs.partner[p]]]++] = static_cast<int>(2 * p + 1);
  }
  for (std::size_t c = 0; c < s.wc_sphere.size(); ++c) s.incident[fill[s.s_body[s.wc_sphere[c]]]++] = -1 - static_cast<int>(c);
}


bool listsNeedRebuild(const Simulation::State& s) {
  if (!s.list_current) return true;
  const double moved = s.max_moved;
  double wall_moved = 0;
  for (std::size_t k = 0; k < s.walls.size(); ++k)
    wall_moved = std::max(wall_moved, s.walls[k].approach(s.wall_shift_now[k] - s.wall_shift_at_build[k]));
  // A sphere-sphere gap shrinks by at most twice the largest sphere displacement, a sphere-wall gap by the
  // displacement plus the wall's.
  return 2 * moved >= s.skin_length || moved + wall_moved >= s.skin_length;
}

namespace {

// Bodies that left the periodic cell come back in at the other side, with their spheres.
void wrapPeriodicBodies(Simulation::State& s) {
  if (!s.periodicity.any()) return;
  const int n = s.bodyCount();
  for (int b = 0; b < n; ++b) {
    Vec3 shift = Vec3::Zero();
    for (int k = 0; k < 3; ++k)
      if (s.periodicity.periodic[k])
        shift[k] = -s.periodicity.length[k] * std::floor((s.x[b][k] - s.periodicity.lo[k]) / s.periodicity.length[k]);
    if (shift.isZero()) continue;
    s.x[b] += shift;
    for (int i = s.sphere_begin[b]; i < s.sphere_begin[b + 1]; ++i) s.s_pos[i] += shift;
  }
}

// The skin for the coming lists: wide enough that the fastest sphere needs about kStepsPerBuild steps to use
// it up, never below the base skin nor above the widest. A falling pour rebuilds far less often so; a dense
// bed keeps the base skin. Which pairs the lists hold never changes the forces, only the cost.
double adaptiveSkin(const Simulation::State& s) {
  constexpr double kStepsPerBuild = 20;
  const int n = s.bodyCount();
  double fastest = 0;
  for (int b = 0; b < n; ++b)
    fastest = std::max(fastest, s.v[b].norm() + s.w[b].norm() * s.shapes[s.shape[b]].bounding_radius);
  return std::clamp(2 * fastest * s.settings.time_step * kStepsPerBuild, s.base_skin, s.max_skin);
}

}  // namespace

void rebuildContactLists(Simulation::State& s) {
  wrapPeriodicBodies(s);
  s.skin_length = adaptiveSkin(s);
  PairList pairs;
  buildPairList(s.s_pos, s.s_radius, s.s_body, s.skin_length, s.threads, pairs, s.periodicity);
  std::vector<Vec3> history;
  carryPairHistory(s.pairs, s.pair_history, pairs, history, s.threads);
  s.pairs = std::move(pairs);
  s.pair_history = std::move(history);
  s.pair_i.resize(s.pairs.size());
  const int rows = s.sphereCount();
  for (int i = 0; i < rows; ++i)
    for (int p = s.pairs.row_start[i]; p < s.pairs.row_start[i + 1]; ++p) s.pair_i[p] = i;
  s.pair_out.assign(s.pairs.size(), ContactOutput{});

  buildWallCandidates(s);
  buildIncidence(s);

  s.s_pos_at_build = s.s_pos;
  s.max_moved = 0;
  s.wall_shift_at_build = s.wall_shift_now;
  s.list_current = true;
  ++s.stats.neighbor_rebuilds;
  s.stats.pair_count = static_cast<long>(s.pairs.size() + s.wc_sphere.size());
}

}  // namespace cubepack
