#pragma once
// The DEM world: rigid multi-sphere bodies, plane walls, gravity, and the time step (docs/step.md).
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cubepack/material.hpp"
#include "cubepack/neighbor_grid.hpp"
#include "cubepack/shape.hpp"
#include "cubepack/wall.hpp"

namespace cubepack {

struct SimulationSettings {
  Material material;                      ///< particle material
  Material wall_material;                 ///< wall material
  Vec3 gravity{0, 0, -9.81};              ///< (m/s^2)
  double time_step = 1e-5;                ///< (s)
  double skin = 0.25;                     ///< Verlet skin as a fraction of the smallest element radius (-)
  int threads = 0;                        ///< OpenMP threads; 0: all cores
  Periodicity periodicity;                ///< periodic axes (a periodic floor bed: x and y)
  CoulombLimit coulomb_limit = CoulombLimit::Elastic;  ///< what sliding friction is limited by
};

/// How a body starts.
struct BodyInit {
  int shape = 0;                                ///< template id from addShape
  Vec3 position = Vec3::Zero();                 ///< centre of mass (m)
  Quat orientation = Quat::Identity();          ///< shape frame -> world
  Vec3 velocity = Vec3::Zero();                 ///< (m/s)
  Vec3 angular_velocity = Vec3::Zero();         ///< world frame (rad/s)
};

/// Raised when the state stops being finite; names the step and the body.
class SimulationError : public std::runtime_error {
 public:
  SimulationError(long step, int body, const std::string& what)
      : std::runtime_error(what), step(step), body(body) {}
  long step;
  int body;
};

/// One element-element (or element-wall) contact with a positive overlap, for analysis.
struct ContactRecord {
  int body_i = 0;          ///< first body
  int body_j = -1;         ///< second body, or -1 - wall index for a wall contact
  int sphere_i = 0;        ///< element index within body i's template
  int sphere_j = 0;        ///< element index within body j's template (0 for a wall)
  Vec3 point;              ///< contact point, world frame (m)
  Vec3 normal;             ///< unit normal from i to j (-)
  Vec3 force;              ///< force on i (N)
  double overlap = 0;      ///< (m)
};

/// Counters of the last steps, for throughput and diagnostics.
struct StepStats {
  long neighbor_rebuilds = 0;  ///< neighbour list builds so far
  long pair_count = 0;         ///< element pairs in the current list
  double max_overlap = 0;      ///< largest element overlap seen so far (m)
};

class Simulation {
 public:
  explicit Simulation(const SimulationSettings& settings);
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  int addShape(const ShapeTemplate& shape);
  int addBody(const BodyInit& body);
  /// Add bodies to a running simulation (a pour in batches) without evaluating the forces again: that would
  /// advance every existing contact's tangential history a second time within one step. The bodies already
  /// there keep their forces; each new one starts with gravity alone, its contacts (it should have none) acting
  /// from the next step, when the lists are rebuilt to take it in.
  void addBodiesInFlight(const std::vector<BodyInit>& bodies);
  int addWall(const PlaneWall& wall);
  int addWall(const CylinderWall& wall);
  /// Move every wall with the container (on top of each wall's own motion).
  void setContainerMotion(const ContainerMotion& motion);
  const ContainerMotion& containerMotion() const;

  /// Advance by one time step (velocity Verlet; see docs/step.md). Throws SimulationError on a non-finite state.
  void step();
  void run(long steps);
  /// Bring sphere positions, contact lists and forces up to date with the current state without stepping
  /// (the first step does it anyway); contactForce() and contacts() then describe step 0.
  void evaluateForces();

  double time() const;
  long stepCount() const;
  const SimulationSettings& settings() const;
  const StepStats& stats() const;

  int bodyCount() const;
  int wallCount() const;
  int shapeCount() const;
  const ShapeTemplate& shape(int id) const;
  int bodyShape(int body) const;
  double bodyMass(int body) const;
  Vec3 position(int body) const;
  Quat orientation(int body) const;            ///< shape frame -> world
  Vec3 velocity(int body) const;
  Vec3 angularVelocity(int body) const;        ///< world frame
  Vec3 angularMomentum(int body) const;        ///< about the body's centre, world frame
  Vec3 contactForce(int body) const;           ///< total contact force in the last step (N)
  Vec3 contactTorque(int body) const;          ///< total contact torque about the centre in the last step (N m)
  Vec3 wallDisplacement(int wall, double t) const;  ///< the wall's displacement from rest at time t (m)

  double kineticEnergy() const;                ///< translational + rotational (J)
  double potentialEnergy() const;              ///< gravitational, -m g.x summed (J)

  /// The contacts with positive overlap after the last force evaluation.
  std::vector<ContactRecord> contacts() const;

  /// Largest overlap between bodies (or a body and a wall) in the current configuration, as a fraction of
  /// the smaller element radius, with the bodies it occurs between (body_j < 0: wall -1 - body_j).
  struct Overlap { double fraction = 0; int body_i = -1; int body_j = -1; };
  Overlap largestOverlap();

  /// Everything that evolves, for checkpoints: restoring it into a Simulation set up with the same shapes,
  /// bodies and walls continues the run bit for bit, down to when the contact lists are rebuilt.
  struct DynamicState {
    double time = 0;
    long step = 0;
    StepStats stats;
    std::vector<Vec3> x, v, L_body, F, T, F_contact;
    std::vector<Quat> q;
    std::vector<int> pair_sphere_i, pair_sphere_j;  ///< the candidate pairs (sphere indices), in list order
    std::vector<Vec3> pair_history;                 ///< their tangential history (m)
    std::vector<int> wall_sphere, wall_index;       ///< the sphere-wall candidates
    std::vector<Vec3> wall_history;                 ///< (m)
    std::vector<Vec3> sphere_position_at_build;     ///< where the spheres were when the lists were built (m)
    std::vector<Vec3> wall_shift_at_build;          ///< where the walls were then (m)
    double skin_length = 0;                         ///< the lists' skin (m)
    bool lists_current = false;
    bool forces_current = false;
  };
  DynamicState dynamicState() const;
  void restoreDynamicState(const DynamicState& state);

  /// Replace a body's state (used by scenario set-up).
  void setBodyState(int body, const Vec3& position, const Quat& orientation, const Vec3& velocity,
                    const Vec3& angular_velocity);

 /// The flat-array state; opaque here, defined in the engine's sources.
  struct State;

 private:
  std::unique_ptr<State> s_;
};

/// A time step that resolves every contact: a fraction of the Rayleigh time of the smallest element sphere
/// and of the Hertz contact time at `max_speed` for the lightest effective mass (s).
[[nodiscard]] double autoTimeStep(const std::vector<ShapeTemplate>& shapes, const Material& material,
                                  const Material& wall_material, double max_speed);

}  // namespace cubepack
