#pragma once
// The hot state of a Simulation in flat arrays, one per field, addressed by index (private to the engine).
#include <vector>

#include "cubepack/neighbor_grid.hpp"
#include "cubepack/simulation.hpp"

namespace cubepack {

/// What one contact contributes to its bodies in one step.
struct ContactOutput {
  Vec3 force_i = Vec3::Zero();   ///< force on body i (N); body j gets -force_i
  Vec3 torque_i = Vec3::Zero();  ///< torque on body i about its centre (N m)
  Vec3 torque_j = Vec3::Zero();  ///< torque on body j about its centre (N m); unused for walls
  double overlap = 0;            ///< > 0 while touching (m)
};

/// A wall of either kind, as the contact stages see it.
struct WallGeometry {
  bool cylinder = false;       ///< false: plane (point, direction = normal); true: inside of a cylinder
  Vec3 point = Vec3::Zero();   ///< at rest (m)
  Vec3 direction = Vec3::UnitZ();  ///< plane normal into the particle side, or cylinder axis (-)
  double radius = 0;           ///< cylinder radius (m)
  SinusoidalMotion motion;     ///< the wall's own motion

  /// Overlap of a sphere (centre c, radius r) with the wall moved by `shift`; `normal` from sphere to wall.
  double overlap(const Vec3& shift, const Vec3& c, double r, Vec3& normal) const {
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

struct Simulation::State {
  SimulationSettings settings;
  PairParameters particle_pair;  ///< particle-particle law parameters
  PairParameters wall_pair;      ///< particle-wall law parameters
  int threads = 1;
  double time = 0;
  long step = 0;
  StepStats stats;
  bool forces_current = false;   ///< F and T belong to the current positions
  bool list_current = false;     ///< the contact lists cover the current positions

  double min_sphere_radius = 1e300;  ///< smallest surface element radius (m)
  double max_sphere_radius = 0;      ///< largest (m)
  double skin_length = 0;        ///< Verlet skin of the current lists (m)
  double base_skin = 0;          ///< the skin of slow beds: settings.skin x smallest element radius (m)
  double max_skin = 0;           ///< the widest skin, for fast flows: twice the smallest element radius (m)

  std::vector<ShapeTemplate> shapes;

  // Bodies.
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

  // Surface element spheres (interior ones never touch anything and are not kept here).
  std::vector<int> s_body, s_element;
  std::vector<Vec3> s_local;        ///< centre in the body's principal frame (m)
  std::vector<double> s_radius;
  std::vector<Vec3> s_pos;          ///< centre, world frame (m)
  std::vector<Vec3> s_pos_at_build; ///< centre when the lists were built
  double max_moved = 0;             ///< largest sphere displacement since the lists were built (m)

  // Walls.
  std::vector<WallGeometry> walls;
  ContainerMotion container;                 ///< moves every wall
  std::vector<Vec3> wall_shift_at_build;     ///< displacement of each wall when the lists were built
  std::vector<Vec3> wall_shift_now, wall_velocity_now;  ///< each wall's displacement and velocity at `time` (moveWalls)
  Periodicity periodicity;

  // Sphere-sphere candidate pairs (within the skin) with their tangential history and outputs.
  PairList pairs;
  std::vector<int> pair_i;          ///< first sphere of each pair (row of the compressed list)
  std::vector<Vec3> pair_history;
  std::vector<ContactOutput> pair_out;

  // Sphere-wall candidates, sorted by sphere then wall.
  std::vector<int> wc_sphere, wc_wall;
  std::vector<Vec3> wc_history;
  std::vector<ContactOutput> wc_out;

  // For each body, the contacts it takes part in, in a fixed order, so forces are summed the same way on
  // any thread count: entry e >= 0 is pair e/2 on side e%2 (0: i, 1: j); e < 0 is wall contact -1-e.
  std::vector<int> incident_start, incident;

  int bodyCount() const { return static_cast<int>(x.size()); }
  int sphereCount() const { return static_cast<int>(s_body.size()); }
  /// The drive: wall k's displacement and velocity at any time t (the step reads them from moveWalls).
  Vec3 wallDisplacement(int k, double t) const { return walls[k].motion.displacement(t) + container.displacement(t); }
  Vec3 wallVelocity(int k, double t) const { return walls[k].motion.velocity(t) + container.velocity(t); }
};

// Below these sizes a loop runs on one thread: forking and joining threads would cost more than the work, and
// spinning threads at barriers make a small job on a shared machine many times slower.
inline constexpr int kParallelBodies = 128;
inline constexpr long kParallelItems = 4096;

// Stages of the time step (docs/step.md), each in its own file.
void moveWalls(Simulation::State& s);               // each wall's displacement and velocity at s.time
void kickDriftAndPlace(Simulation::State& s, double dt);  // v, L += dt/2 kick; x, q drift; spheres placed
void updateSpheres(Simulation::State& s);           // sphere world positions, body angular velocities, max_moved
double placeSpheres(Simulation::State& s, int b);   // the same for body b; its largest squared displacement
bool listsNeedRebuild(const Simulation::State& s);  // has any gap closed by more than the skin?
void rebuildContactLists(Simulation::State& s);     // wrap periodic bodies, new candidate lists, history carried over
void buildIncidence(Simulation::State& s);          // each body's contacts in a fixed order
void computeForces(Simulation::State& s);           // contact laws, then per-body sums with gravity
void kickAndCheck(Simulation::State& s, double dt); // v, L += dt/2 kick; throws SimulationError if not finite
void reportNonFinite(const Simulation::State& s, int body);  // throws SimulationError naming step and body

}  // namespace cubepack
