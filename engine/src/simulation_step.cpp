// The time step, stage by stage (docs/step.md). Velocity Verlet: contact velocities are the half-step ones.
#include "simulation_state.hpp"

namespace cubepack {

// The drive of a vibration job: where each wall is and how fast it moves at the state's time. Every stage that
// sees a wall reads these; the state keeps them current whenever its time or the motion changes.
void moveWalls(Simulation::State& s) {
  const std::size_t walls = s.walls.size();
  s.wall_shift_now.resize(walls);
  s.wall_velocity_now.resize(walls);
  for (std::size_t k = 0; k < walls; ++k) {
    s.wall_shift_now[k] = s.wallDisplacement(int(k), s.time);
    s.wall_velocity_now[k] = s.wallVelocity(int(k), s.time);
  }
}

void Simulation::step() {
  State& s = *s_;
  const double dt = s.settings.time_step;
  if (!s.forces_current) evaluateForces();  // first step, or the state was changed from outside
  kickDriftAndPlace(s, dt);  // v(t + dt/2), L(t + dt/2) from F(t), T(t); x(t + dt), q(t + dt); spheres follow
  s.time += dt;
  ++s.step;
  moveWalls(s);              // the walls at t + dt
  if (listsNeedRebuild(s)) rebuildContactLists(s);
  computeForces(s);          // F(t + dt), T(t + dt)
  kickAndCheck(s, dt);       // v(t + dt), L(t + dt); stop on a non-finite state
}

void Simulation::evaluateForces() {
  State& s = *s_;
  updateSpheres(s);
  if (listsNeedRebuild(s)) rebuildContactLists(s);
  computeForces(s);
}

void Simulation::run(long steps) {
  for (long i = 0; i < steps; ++i) step();
}

}  // namespace cubepack
