// Damping sized per body pair (docs/physics.md §2, `damping_scope`): the dashpots of the element contacts
// between two bodies (or a body and a wall) share out what one contact of the pair's whole stiffness would
// have, so that the pair's restitution does not depend on how many element contacts it makes.
//
// An element contact's normal dashpot is c_n sqrt(6 m k_i), k_i = 2 E* a_i its normal stiffness (a_i its
// contact radius). Scaled by sqrt(k_i / sum_j k_j) it becomes c_n sqrt(6 m) k_i / sqrt(sum_j k_j), and the
// pair's dashpots add up to c_n sqrt(6 m sum_j k_j): the dashpot of one Hertz contact whose stiffness is the
// pair's. With equal overlaps (a face, an edge or a vertex first) the pair then follows that one contact's
// scaled equation exactly, and so has its restitution; the tangential dashpot is scaled alike.
#include <cmath>
#include <utility>
#include <vector>

#include "simulation_state.hpp"

namespace cubepack {

namespace {

// Body b's shares: of the pairs it owns (its partner has the higher index) and of its wall contacts. Each
// contact is written by its owner alone, and each sum is taken in the owner's incidence order, so the result
// does not depend on which thread does it.
void bodyShares(const Model& m, const Bodies& bodies, const Spheres& spheres, PairContacts& pairs,
                WallContacts& wall_contacts, const Walls& walls, int b, std::vector<std::pair<int, double>>& sums) {
  sums.clear();
  auto sumFor = [&](int partner) -> double& {
    for (auto& [key, sum] : sums)
      if (key == partner) return sum;
    sums.emplace_back(partner, 0.0);
    return sums.back().second;
  };
  // The partner of each contact: another body's index, or -1 - wall; -2 - ... never occurs.
  auto partnerOf = [&](int entry, double& weight) -> int {
    weight = 0;
    if (entry < 0) {
      const int c = -1 - entry, i = wall_contacts.sphere[c], wall = wall_contacts.wall[c];
      Vec3 normal;
      const double overlap = walls.geometry[wall].overlap(walls.shift[wall], spheres.pos[i], spheres.radius[i], normal);
      if (overlap > 0) weight = std::sqrt(spheres.radius[i] * overlap);
      return -1 - wall;
    }
    const int p = entry >> 1, i = pairs.first[p], j = pairs.list.partner[p];
    const int other = spheres.body[(entry & 1) ? i : j];
    if (other < b) return other;  // owned by the other body
    const double ri = spheres.radius[i], rj = spheres.radius[j];
    const double overlap = ri + rj - m.periodicity.minimumImage(spheres.pos[j] - spheres.pos[i]).norm();
    if (overlap > 0) weight = std::sqrt(ri * rj / (ri + rj) * overlap);
    return other;
  };
  for (int e = bodies.incident_start[b]; e < bodies.incident_start[b + 1]; ++e) {
    double weight;
    const int partner = partnerOf(bodies.incident[e], weight);
    if (partner >= b || partner < 0) sumFor(partner) += weight;
  }
  for (int e = bodies.incident_start[b]; e < bodies.incident_start[b + 1]; ++e) {
    double weight;
    const int entry = bodies.incident[e];
    const int partner = partnerOf(entry, weight);
    if (partner >= 0 && partner < b) continue;
    const double sum = sumFor(partner);
    const double share = weight > 0 ? std::sqrt(weight / sum) : 1.0;
    if (entry < 0) wall_contacts.damping[-1 - entry] = share;
    else pairs.damping[entry >> 1] = share;
  }
}

}  // namespace

void pairDampingShares(const Model& m, const Bodies& bodies, const Spheres& spheres, PairContacts& pairs,
                       WallContacts& wall_contacts, const Walls& walls, ThreadTeam* team) {
  pairs.damping.resize(pairs.size());
  wall_contacts.damping.resize(wall_contacts.size());
  const int n = bodies.count();
  forEachMember(team, membersFor(team, n >= kParallelBodies), [&](int t, int members) {
    std::vector<std::pair<int, double>> sums;
    for (int b = shareBegin(n, t, members), end = shareBegin(n, t + 1, members); b < end; ++b)
      bodyShares(m, bodies, spheres, pairs, wall_contacts, walls, b, sums);
  });
}

}  // namespace cubepack
