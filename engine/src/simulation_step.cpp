// The time step, stage by stage (docs/step.md). Velocity Verlet: contact velocities are the half-step ones.
#include "simulation_state.hpp"

namespace cubepack {

// The drive of a vibration job: where each wall is and how fast it moves at time t. Every stage that sees a
// wall reads these; the state keeps them current whenever its time or the motion changes.
void moveWalls(Walls& walls, double t) {
  const int n = walls.count();
  walls.shift.resize(n);
  walls.velocity.resize(n);
  for (int k = 0; k < n; ++k) {
    walls.shift[k] = walls.displacementAt(k, t);
    walls.velocity[k] = walls.velocityAt(k, t);
  }
}

namespace {

// The team of the hot stages, made when they first run (threads > 1).
void makeTeam(Simulation::State& s) {
  if (!s.team && s.model.threads > 1) s.team = std::make_unique<ThreadTeam>(s.model.threads);
}

void rebuildIfNeeded(Simulation::State& s) {
  // Where `moved` holds only bounds that allow a rebuild, every sphere is placed and the exact displacement
  // decides, so the lists are rebuilt at exactly the steps they would be with every sphere placed each step.
  if (!s.spheres.moved_exact && (!s.list_current || listsNeedRebuild(s.spheres, s.walls, s.skin.length)))
    updateSpheres(s.bodies, s.spheres, s.team.get());
  if (s.list_current && !listsNeedRebuild(s.spheres, s.walls, s.skin.length)) return;
  rebuildContactLists(s.model, s.skin, s.bodies, s.spheres, s.pairs, s.wall_contacts, s.walls, s.stats, s.team.get());
  s.list_current = true;
}

// Forces at the current positions; with kick_dt > 0 followed, body by body, by the closing half kick.
void forces(Simulation::State& s, double kick_dt = 0) {
  const int bad = computeForces(s.model, s.bodies, s.spheres, s.pairs, s.wall_contacts, s.walls, s.stats, s.team.get(),
                                kick_dt);
  s.forces_current = true;
  if (bad >= 0) reportNonFinite(s.bodies, bad, s.step);
}

}  // namespace

void Simulation::step() {
  State& s = *s_;
  const double dt = s.model.settings.time_step;
  makeTeam(s);
  if (!s.forces_current) evaluateForces();  // first step, or the state was changed from outside
  kickDriftAndPlace(s.bodies, s.spheres, dt, s.team.get());  // v(t + dt/2), L(t + dt/2) from F(t), T(t); x(t + dt), q(t + dt); spheres follow
  s.time += dt;
  ++s.step;
  moveWalls(s.walls, s.time);  // the walls at t + dt
  rebuildIfNeeded(s);
  forces(s, dt);  // F(t + dt), T(t + dt); then kickAndCheck fused in: v(t + dt), L(t + dt), stop if not finite
}

void Simulation::evaluateForces() {
  State& s = *s_;
  makeTeam(s);
  updateSpheres(s.bodies, s.spheres, s.team.get());
  rebuildIfNeeded(s);
  forces(s);
}

void Simulation::run(long steps) {
  for (long i = 0; i < steps; ++i) step();
}

}  // namespace cubepack
