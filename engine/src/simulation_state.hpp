#pragma once
// The hot state of a Simulation in flat arrays, one per field, addressed by index (private to the engine).
#include <algorithm>
#include <array>
#include <memory>
#include <vector>

#include "cubepack/neighbor_grid.hpp"
#include "cubepack/simulation.hpp"
#include "thread_team.hpp"

namespace cubepack {

/// What one contact exerts in one step.
struct ContactOutput {
  Vec3 force_i = Vec3::Zero();   ///< force on body i (N); body j gets -force_i
  double overlap = 0;            ///< > 0 while touching (m)
};

/// What one touching contact adds to one of its bodies, as the per-body sums of several threads read it back.
struct BodyShare {
  int body;
  Vec3 force;   ///< (N)
  Vec3 torque;  ///< about the body's centre (N m)
};

/// One team member's shares of the contacts it evaluated, in index order, one list for each member that sums
/// bodies (to[u]: the shares of member u's bodies), on cache lines of their own: members append at once.
struct alignas(64) ContactShares {
  std::vector<std::vector<BodyShare>> to;
};

/// A wall of either kind, as the contact stages see it.
struct WallGeometry {
  bool cylinder = false;       ///< false: plane (point, direction = normal); true: inside of a cylinder
  Vec3 point = Vec3::Zero();   ///< at rest (m)
  Vec3 direction = Vec3::UnitZ();  ///< plane normal into the particle side, or cylinder axis (-)
  double radius = 0;           ///< cylinder radius (m)
  SinusoidalMotion motion;     ///< the wall's own motion

  /// Overlap of a sphere (centre c, radius r) with the wall moved by `shift`; `normal` from sphere to wall.
  /// Always inlined: it is called per wall candidate in the force loop, where GCC's size limits may keep it
  /// out of line.
  [[gnu::always_inline]] double overlap(const Vec3& shift, const Vec3& c, double r, Vec3& normal) const {
    const Vec3 rel = c - point - shift;
    if (!cylinder) {
      normal = -direction;
      return r - rel.dot(direction);
    }
    const Vec3 radial = rel - rel.dot(direction) * direction;
    const double rho = radial.norm();
    normal = rho > 0 ? Vec3(radial / rho) : Vec3(direction.unitOrthogonal());
    return r + rho - radius;
  }
  /// How far a displacement moves the wall towards the particles (m).
  double approach(const Vec3& displacement) const {
    return cylinder ? (displacement - displacement.dot(direction) * direction).norm() : std::abs(displacement.dot(direction));
  }
};

/// What every stage may read and no stage changes: the settings, the contact laws, the shapes.
struct Model {
  SimulationSettings settings;
  PairParameters particle_pair;  ///< particle-particle law parameters
  PairParameters wall_pair;      ///< particle-wall law parameters
  int threads = 1;
  Periodicity periodicity;
  std::vector<ShapeTemplate> shapes;
};

/// The rigid bodies, index b.
struct Bodies {
  std::vector<int> shape;
  std::vector<double> inv_mass;
  std::vector<Vec3> inv_inertia;   ///< 1 / principal moments (1/(kg m^2))
  std::vector<char> isotropic;     ///< all three principal moments equal
  std::vector<Vec3> x, v;          ///< centre of mass, velocity
  std::vector<Quat> q;             ///< principal frame -> world
  std::vector<Vec3> L_body;        ///< angular momentum in the principal frame (kg m^2/s)
  std::vector<Vec3> w;             ///< angular velocity, world frame (derived from q and L_body)
  std::vector<Vec3> F, T;          ///< total force (with gravity) and torque, world frame
  std::vector<Vec3> F_contact;     ///< contact part of F
  std::vector<int> sphere_begin{0};  ///< surface spheres of body b: sphere_begin[b] .. sphere_begin[b+1]-1
  std::vector<double> reach;       ///< largest distance of a surface sphere centre from the body's centre (m)
  // The poses at the reference: the last list build, or the last placement of every sphere since (at which the
  // exact displacements since the build are known, Spheres::moved_at_reference).
  std::vector<Vec3> x_at_reference;
  std::vector<Quat> q_at_reference;
  // The contacts body b takes part in, incident[incident_start[b]] .. incident[incident_start[b+1]-1], in a
  // fixed order, so forces are summed the same way on any thread count: entry e >= 0 is pair e/2 on side e%2
  // (0: i, 1: j); e < 0 is wall contact -1-e.
  std::vector<int> incident_start, incident;

  int count() const { return static_cast<int>(x.size()); }
};

/// How far the spheres moved since the lists were built, exactly or as a bound: the largest displacement, and
/// a box [lo, hi] that holds every displacement: the displacements' own (exact), or that of each body's shift
/// widened by the bound of its spheres' turn about its centre (bound). The bound's box always holds the exact
/// one. Two spheres' gap shrinks by at most |d_i - d_j|: by twice the largest displacement and by the box's
/// diagonal, so a bed that moves as a whole with a vibrated floor or a shaken container uses up the skin only
/// by how it deforms.
struct SphereMotion {
  double largest = 0;   ///< (m)
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);  ///< (m); lo > hi: nothing added

  /// A displacement, or every displacement within `radius` of `shift`.
  void add(const Vec3& shift, double radius = 0) {
    lo = lo.cwiseMin(shift - Vec3::Constant(radius));
    hi = hi.cwiseMax(shift + Vec3::Constant(radius));
  }
  void merge(const SphereMotion& o) {
    largest = std::max(largest, o.largest);
    lo = lo.cwiseMin(o.lo);
    hi = hi.cwiseMax(o.hi);
  }
  bool empty() const { return lo.x() > hi.x(); }
  /// Bounds of displacements that are one displacement of `reference` plus one of these: the sums of the
  /// largest ones and of the boxes.
  void offsetBy(const SphereMotion& reference) {
    largest += reference.largest;
    if (empty() || reference.empty()) return;
    lo += reference.lo;
    hi += reference.hi;
  }
  /// Corner c (bit k: the high side along axis k) of the box (m).
  Vec3 corner(int c) const {
    Vec3 p;
    for (int k = 0; k < 3; ++k) p[k] = (c >> k) & 1 ? hi[k] : lo[k];
    return p;
  }
  /// The box's diagonal: a bound of |d_i - d_j| for any two spheres (m).
  double spread() const { return empty() ? 0 : (hi - lo).norm(); }
};

/// The surface element spheres, index i (interior ones never touch anything and are not kept).
struct Spheres {
  std::vector<int> body, element;   ///< owning body; element index in its template
  // Centres in the body's principal frame are the shapes' own, kept once: every shape's element centres, shape
  // after shape; shape s's start at shape_local_begin[s], so sphere k's is local(k) below.
  std::vector<Vec3> shape_local;
  std::vector<int> shape_local_begin;
  std::vector<double> radius;
  std::vector<Vec3> pos;            ///< centre, world frame (m)
  std::vector<Vec3> pos_at_build;   ///< centre when the lists were built
  SphereMotion moved;               ///< displacements since the lists were built, or bounds of them
  bool moved_exact = true;          ///< `moved` is exact, not a bound
  SphereMotion moved_at_reference;  ///< the exact displacements since the build at the reference (Bodies)
  // The spheres in some candidate pair or wall candidate, by body: active[active_begin[b]] ..
  // active[active_begin[b+1]-1]. Between list builds only these are placed each step (the others cannot touch
  // anything before the lists are rebuilt), and a bound of every sphere's displacement (the exact one at the
  // reference plus a bound from the bodies' motion since) says whether the exact displacement must be computed.
  std::vector<int> active_begin, active;
  std::vector<int> active_local;    ///< shape_local index of each entry of `active`
  bool bounds_known = false;        ///< active lists and the reference are set
  double min_radius = 1e300;        ///< smallest radius (m)
  double max_radius = 0;            ///< largest (m)

  int count() const { return static_cast<int>(body.size()); }
  /// Sphere k's centre in the principal frame of its body, whose shape is `shape` (m).
  const Vec3& local(int k, int shape) const { return shape_local[shape_local_begin[shape] + element[k]]; }
};

/// Which member of the team evaluates which contacts and sums which bodies in a force evaluation on several
/// threads: member t sums bodies body_start[t] .. body_start[t+1]-1 and evaluates the pairs whose first body is
/// one of them and the wall candidates of them (pair_start, wall_start: the lists are in order of their first
/// sphere, so of its body). A body's terms then come from its own member's contacts, which that member adds in
/// the order one thread would, unless some come from an earlier member's pairs (the body is `mixed`): all terms
/// of those go through the members' lists of shares, summed after a barrier in that order again.
struct MemberShares {
  int members = 0;                   ///< 0: not worked out for the current lists (every list build resets it)
  std::vector<int> body_start;
  std::vector<long> pair_start, wall_start;
  std::vector<int> owner;            ///< the member that sums body b
  std::vector<unsigned char> mixed;  ///< body b takes terms from another member's pairs
};

/// Sphere-sphere candidate pairs (within the skin), index p, with their tangential history and outputs.
struct PairContacts {
  PairList list;                    ///< second sphere of each pair: list.partner[p]; rows by first sphere
  std::vector<int> first;           ///< first sphere of each pair (the row of the compressed list)
  std::vector<std::array<int, 2>> bodies;  ///< the bodies of each pair's spheres, read with the pair in order
  std::vector<Vec3> history;        ///< tangential displacement (m)
  std::vector<ContactOutput> out;   ///< valid where `touching`
  std::vector<ContactShares> shares;  ///< per team member, after a force evaluation on several threads
  MemberShares member_shares;       ///< of these pairs and the wall candidates (several threads)
  std::vector<unsigned char> touching;  ///< touching at the last force evaluation (1 after a list build: unknown)
  std::vector<double> damping;      ///< dashpot share in its body pair (pair damping scope; pair_damping.cpp)
  NeighborGrid grid;                ///< the neighbour search's arrays, kept for the next list build

  std::size_t size() const { return list.size(); }
};

/// Sphere-wall candidates, index c, sorted by sphere then wall.
struct WallContacts {
  std::vector<int> sphere, wall;
  std::vector<int> body;            ///< the body of each candidate's sphere, read with the candidate in order
  std::vector<Vec3> history;        ///< tangential displacement (m)
  std::vector<ContactOutput> out;   ///< valid where `touching`
  std::vector<ContactShares> shares;  ///< as PairContacts::shares
  std::vector<unsigned char> touching;  ///< touching at the last force evaluation (1 after a list build: unknown)
  std::vector<double> damping;      ///< dashpot share in its body-wall pair (pair damping scope)

  std::size_t size() const { return sphere.size(); }
};

/// The walls, index k, and their drive.
struct Walls {
  std::vector<WallGeometry> geometry;
  ContainerMotion container;        ///< moves every wall
  std::vector<Vec3> shift, velocity;  ///< each wall's displacement and velocity at the state's time (moveWalls)
  std::vector<Vec3> shift_at_build;   ///< each wall's displacement when the lists were built

  int count() const { return static_cast<int>(geometry.size()); }
  /// The drive: wall k's displacement and velocity at any time t (the step reads them from moveWalls).
  Vec3 displacementAt(int k, double t) const { return geometry[k].motion.displacement(t) + container.displacement(t); }
  Vec3 velocityAt(int k, double t) const { return geometry[k].motion.velocity(t) + container.velocity(t); }
};

/// The Verlet skin of the contact lists.
struct ListSkin {
  double length = 0;  ///< skin of the current lists (m)
  double base = 0;    ///< the skin of slow beds: settings.skin x smallest element radius (m)
  double widest = 0;  ///< the widest, for fast flows: twice the smallest element radius (m)
};

struct Simulation::State {
  Model model;
  double time = 0;
  long step = 0;
  StepStats stats;
  bool forces_current = false;   ///< F and T belong to the current positions
  bool list_current = false;     ///< the contact lists cover the current positions
  ListSkin skin;

  Bodies bodies;
  Spheres spheres;
  PairContacts pairs;
  WallContacts wall_contacts;
  Walls walls;

  std::unique_ptr<ThreadTeam> team;  ///< the threads of the hot stages, made at the first step (threads > 1)
};

// Below these sizes a loop runs on one thread: forking and joining threads would cost more than the work, and
// spinning threads at barriers make a small job on a shared machine many times slower.
inline constexpr int kParallelBodies = 128;
inline constexpr long kParallelItems = 4096;

/// How many members of `team` share a stage: all of them, or only the caller when there is no team or the
/// work is too small to share.
inline int membersFor(const ThreadTeam* team, bool worth_sharing) {
  return team != nullptr && worth_sharing ? team->size() : 1;
}

/// job(member, members) on members 0 .. members - 1 of `team` (members from membersFor).
template <class Job>
void forEachMember(ThreadTeam* team, int members, Job&& job) {
  if (members == 1) {
    job(0, 1);
    return;
  }
  team->run([&](int member) { job(member, members); });
}

/// Member t's share [begin, end) of n items split evenly among `members`.
inline long shareBegin(long n, int t, int members) { return n * t / members; }

// Stages of the time step (docs/step.md), each in its own file; each names the groups it reads (const) and
// writes.
void moveWalls(Walls& walls, double t);  // each wall's displacement and velocity at t
void kickDriftAndPlace(Bodies& bodies, Spheres& spheres, double dt, ThreadTeam* team);  // v, L kick; x, q drift; spheres
void updateSpheres(Bodies& bodies, Spheres& spheres, ThreadTeam* team);  // every sphere placed, body ω, exact `moved`
void placeSpheres(Bodies& bodies, Spheres& spheres, int b, SphereMotion& moved);  // the same for body b; its
                                                    // spheres' displacements added (largest: squared)
void placeActiveSpheres(Bodies& bodies, Spheres& spheres, int b);  // body ω, active spheres placed
void boundSphereMotion(const Bodies& bodies, int b, SphereMotion& moved);  // bounds of body b's spheres'
                                                    // displacements since the reference added
void findActiveSpheres(const Bodies& bodies, Spheres& spheres, const PairContacts& pairs,
                       const WallContacts& wall_contacts);  // the active lists, after a list build
bool listsNeedRebuild(const Spheres& spheres, const Walls& walls, double skin);  // may a gap have closed by the skin?
void rebuildContactLists(const Model& model, ListSkin& skin, Bodies& bodies, Spheres& spheres, PairContacts& pairs,
                         WallContacts& wall_contacts, Walls& walls, StepStats& stats,
                         ThreadTeam* team);  // wrap periodic bodies, new candidate lists, history carried over
void preparePairs(const Spheres& spheres, PairContacts& pairs);  // each pair's bodies; outputs sized, touching unknown
void prepareWallContacts(const Spheres& spheres, WallContacts& contacts);  // each candidate's body; outputs sized,
                                                                         // touching unknown
void buildIncidence(Bodies& bodies, const Spheres& spheres, const PairContacts& pairs,
                    const WallContacts& wall_contacts);  // each body's contacts in a fixed order
// With the pair damping scope: each contact's share of its body pair's dashpot, from the current overlaps.
void pairDampingShares(const Model& model, const Bodies& bodies, const Spheres& spheres, PairContacts& pairs,
                       WallContacts& wall_contacts, const Walls& walls, ThreadTeam* team);
// Contact laws, then per-body sums; with kick_dt > 0 each body is then kicked by kick_dt/2 and checked in the
// same pass (the step's kickAndCheck). Returns the first body whose state is not finite, or -1.
int computeForces(const Model& model, Bodies& bodies, const Spheres& spheres, PairContacts& pairs,
                  WallContacts& wall_contacts, const Walls& walls, StepStats& stats, ThreadTeam* team,
                  double kick_dt = 0);
void kickBody(Bodies& bodies, int b, double h);   // v += h F/m, L += h T
bool finiteBody(const Bodies& bodies, int b);     // x, v, L and q all finite
void reportNonFinite(const Bodies& bodies, int body, long step);  // throws SimulationError naming step and body

}  // namespace cubepack
