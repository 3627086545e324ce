#include "cubepack/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <stdexcept>

#include "simulation_state.hpp"

namespace cubepack {

Simulation::Simulation(const SimulationSettings& settings) : s_(std::make_unique<State>()) {
  if (!(settings.time_step > 0)) throw std::invalid_argument("time_step must be > 0");
  if (!(settings.skin > 0)) throw std::invalid_argument("skin must be > 0");
  Model& m = s_->model;
  m.settings = settings;
  m.particle_pair = pairParameters(settings.material, settings.material);
  m.wall_pair = pairParameters(settings.material, settings.wall_material);
  m.particle_pair.coulomb_on_total_normal = m.wall_pair.coulomb_on_total_normal =
      settings.coulomb_limit == CoulombLimit::Total;
  m.threads = settings.threads > 0 ? settings.threads : omp_get_num_procs();
  m.periodicity = settings.periodicity;
  for (int k = 0; k < 3; ++k)
    if (settings.periodicity.periodic[k] && !(settings.periodicity.length[k] > 0))
      throw std::invalid_argument("periodic length must be > 0");
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

int Simulation::addShape(const ShapeTemplate& shape) {
  if (!(shape.mass > 0) || !(shape.inertia.minCoeff() > 0)) throw std::invalid_argument("shape without mass or inertia");
  s_->model.shapes.push_back(shape);
  Spheres& spheres = s_->spheres;
  spheres.shape_local_begin.push_back(static_cast<int>(spheres.shape_local.size()));
  spheres.shape_local.insert(spheres.shape_local.end(), shape.centres.begin(), shape.centres.end());
  return static_cast<int>(s_->model.shapes.size()) - 1;
}

int Simulation::addBody(const BodyInit& body) {
  State& s = *s_;
  const Model& m = s.model;
  if (body.shape < 0 || body.shape >= static_cast<int>(m.shapes.size())) throw std::invalid_argument("unknown shape id");
  const ShapeTemplate& t = m.shapes[body.shape];
  Bodies& bodies = s.bodies;
  Spheres& spheres = s.spheres;
  const int b = bodies.count();
  bodies.shape.push_back(body.shape);
  bodies.inv_mass.push_back(1.0 / t.mass);
  bodies.inv_inertia.push_back(t.inertia.cwiseInverse());
  bodies.isotropic.push_back(t.inertia.maxCoeff() - t.inertia.minCoeff() <= 1e-12 * t.inertia.maxCoeff());
  bodies.x.push_back(body.position);
  bodies.v.push_back(body.velocity);
  bodies.q.push_back(Quat::Identity());
  bodies.L_body.push_back(Vec3::Zero());
  bodies.w.push_back(Vec3::Zero());
  bodies.F.push_back(Vec3::Zero());
  bodies.T.push_back(Vec3::Zero());
  bodies.F_contact.push_back(Vec3::Zero());
  for (std::size_t k = 0; k < t.centres.size(); ++k) {
    if (!t.surface[k]) continue;
    spheres.body.push_back(b);
    spheres.element.push_back(static_cast<int>(k));
    spheres.radius.push_back(t.radii[k]);
    spheres.pos.push_back(body.position);
    spheres.pos_at_build.push_back(body.position);
  }
  bodies.sphere_begin.push_back(spheres.count());
  double reach = 0;
  for (int k = bodies.sphere_begin[b]; k < bodies.sphere_begin[b + 1]; ++k) reach = std::max(reach, spheres.local(k, body.shape).norm());
  bodies.reach.push_back(reach);
  bodies.x_at_reference.push_back(body.position);
  bodies.q_at_reference.push_back(Quat::Identity());
  spheres.bounds_known = false;
  for (std::size_t k = 0; k < t.radii.size(); ++k)
    if (t.surface[k]) {
      spheres.min_radius = std::min(spheres.min_radius, t.radii[k]);
      spheres.max_radius = std::max(spheres.max_radius, t.radii[k]);
    }
  const double r_min = spheres.min_radius, r_max = spheres.max_radius;
  s.skin.base = s.skin.length = m.settings.skin * r_min;
  s.skin.widest = std::max(s.skin.base, 2 * r_min);
  for (int k = 0; k < 3; ++k)
    if (m.periodicity.periodic[k] && m.periodicity.length[k] < 2 * (2 * r_max + s.skin.widest))
      throw std::invalid_argument("periodic length shorter than twice the contact range");
  setBodyState(b, body.position, body.orientation, body.velocity, body.angular_velocity);
  return b;
}

void Simulation::addBodiesInFlight(const std::vector<BodyInit>& added) {
  const bool forces_were_current = s_->forces_current;
  for (const BodyInit& body : added) {
    const int b = addBody(body);
    Bodies& bodies = s_->bodies;
    bodies.F_contact[b] = Vec3::Zero();
    bodies.F[b] = bodies.F_contact[b] + s_->model.settings.gravity / bodies.inv_mass[b];  // as the force sum has it
    bodies.T[b] = Vec3::Zero();
  }
  s_->forces_current = forces_were_current;
}

namespace {
SinusoidalMotion checkedMotion(SinusoidalMotion m) {
  if (m.amplitude != 0) {
    if (!(m.axis.norm() > 0)) throw std::invalid_argument("wall motion axis must not be zero");
    m.axis.normalize();
  }
  return m;
}
}  // namespace

int Simulation::addWall(const PlaneWall& wall) {
  if (!(wall.normal.norm() > 0)) throw std::invalid_argument("wall normal must not be zero");
  WallGeometry w;
  w.point = wall.point;
  w.direction = wall.normal.normalized();
  w.motion = checkedMotion(wall.motion);
  s_->walls.geometry.push_back(w);
  moveWalls(s_->walls, s_->time);
  s_->list_current = false;
  s_->forces_current = false;
  return s_->walls.count() - 1;
}

int Simulation::addWall(const CylinderWall& wall) {
  if (!(wall.axis.norm() > 0)) throw std::invalid_argument("cylinder axis must not be zero");
  if (!(wall.radius > 0)) throw std::invalid_argument("cylinder radius must be > 0");
  WallGeometry w;
  w.cylinder = true;
  w.point = wall.point;
  w.direction = wall.axis.normalized();
  w.radius = wall.radius;
  w.motion = checkedMotion(wall.motion);
  s_->walls.geometry.push_back(w);
  moveWalls(s_->walls, s_->time);
  s_->list_current = false;
  s_->forces_current = false;
  return s_->walls.count() - 1;
}

void Simulation::setContainerMotion(const ContainerMotion& motion) {
  ContainerMotion m = motion;
  for (SinusoidalMotion& term : m.terms) term = checkedMotion(term);
  s_->walls.container = m;
  moveWalls(s_->walls, s_->time);
  s_->forces_current = false;
}

const ContainerMotion& Simulation::containerMotion() const { return s_->walls.container; }

void Simulation::setBodyState(int b, const Vec3& position, const Quat& orientation, const Vec3& velocity,
                              const Vec3& angular_velocity) {
  State& s = *s_;
  Bodies& bodies = s.bodies;
  const ShapeTemplate& t = s.model.shapes[bodies.shape[b]];
  bodies.x[b] = position;
  bodies.v[b] = velocity;
  bodies.q[b] = (orientation.normalized() * t.shape_to_principal.conjugate()).normalized();
  // L in the principal frame = I * (R^T omega).
  bodies.L_body[b] = t.inertia.cwiseProduct(bodies.q[b].conjugate() * angular_velocity);
  bodies.w[b] = angular_velocity;
  s.forces_current = false;
  s.list_current = false;
}

double Simulation::time() const { return s_->time; }
long Simulation::stepCount() const { return s_->step; }
const SimulationSettings& Simulation::settings() const { return s_->model.settings; }
const StepStats& Simulation::stats() const { return s_->stats; }
int Simulation::bodyCount() const { return s_->bodies.count(); }
int Simulation::wallCount() const { return s_->walls.count(); }
int Simulation::shapeCount() const { return static_cast<int>(s_->model.shapes.size()); }
const ShapeTemplate& Simulation::shape(int id) const { return s_->model.shapes.at(id); }
int Simulation::bodyShape(int b) const { return s_->bodies.shape.at(b); }
double Simulation::bodyMass(int b) const { return 1.0 / s_->bodies.inv_mass.at(b); }
Vec3 Simulation::position(int b) const { return s_->bodies.x.at(b); }
Quat Simulation::orientation(int b) const {
  return s_->bodies.q.at(b) * s_->model.shapes[s_->bodies.shape[b]].shape_to_principal;
}
Vec3 Simulation::velocity(int b) const { return s_->bodies.v.at(b); }
Vec3 Simulation::angularVelocity(int b) const {
  return s_->bodies.q.at(b) * s_->bodies.L_body[b].cwiseProduct(s_->bodies.inv_inertia[b]);
}
Vec3 Simulation::angularMomentum(int b) const { return s_->bodies.q.at(b) * s_->bodies.L_body[b]; }
Vec3 Simulation::contactForce(int b) const { return s_->bodies.F_contact.at(b); }
Vec3 Simulation::contactTorque(int b) const { return s_->bodies.T.at(b); }

Vec3 Simulation::wallDisplacement(int k, double t) const { return s_->walls.displacementAt(k, t); }

double Simulation::kineticEnergy() const {
  const Bodies& bodies = s_->bodies;
  double e = 0;
  for (int b = 0; b < bodies.count(); ++b)
    e += 0.5 * bodies.v[b].squaredNorm() / bodies.inv_mass[b] +
         0.5 * bodies.L_body[b].cwiseAbs2().dot(bodies.inv_inertia[b]);
  return e;
}

double Simulation::potentialEnergy() const {
  const Bodies& bodies = s_->bodies;
  double e = 0;
  for (int b = 0; b < bodies.count(); ++b) e -= s_->model.settings.gravity.dot(bodies.x[b]) / bodies.inv_mass[b];
  return e;
}

std::vector<ContactRecord> Simulation::contacts() const {
  const State& s = *s_;
  const Spheres& spheres = s.spheres;
  const PairContacts& pairs = s.pairs;
  const WallContacts& walls = s.wall_contacts;
  std::vector<ContactRecord> out;
  for (std::size_t p = 0; p < pairs.out.size(); ++p) {
    if (!pairs.touching[p] || !(pairs.out[p].overlap > 0)) continue;
    const int i = pairs.first[p], j = pairs.list.partner[p];
    ContactRecord c;
    c.body_i = spheres.body[i];
    c.body_j = spheres.body[j];
    c.sphere_i = spheres.element[i];
    c.sphere_j = spheres.element[j];
    c.normal = s.model.periodicity.minimumImage(spheres.pos[j] - spheres.pos[i]).normalized();
    c.overlap = pairs.out[p].overlap;
    c.point = spheres.pos[i] + (spheres.radius[i] - 0.5 * c.overlap) * c.normal;
    c.force = pairs.out[p].force_i;
    out.push_back(c);
  }
  for (std::size_t k = 0; k < walls.out.size(); ++k) {
    if (!walls.touching[k] || !(walls.out[k].overlap > 0)) continue;
    const int i = walls.sphere[k], wall = walls.wall[k];
    ContactRecord c;
    c.body_i = spheres.body[i];
    c.body_j = -1 - wall;
    c.sphere_i = spheres.element[i];
    c.overlap = s.walls.geometry[wall].overlap(s.walls.shift[wall], spheres.pos[i], spheres.radius[i], c.normal);
    c.point = spheres.pos[i] + (spheres.radius[i] - 0.5 * c.overlap) * c.normal;
    c.force = walls.out[k].force_i;
    out.push_back(c);
  }
  return out;
}

Simulation::Overlap Simulation::largestOverlap() {
  State& s = *s_;
  updateSpheres(s.bodies, s.spheres, s.team.get());
  const Spheres& spheres = s.spheres;
  const Periodicity& periodicity = s.model.periodicity;
  Overlap worst;
  PairList touching;
  buildPairList(spheres.pos, spheres.radius, spheres.body, 0.0, s.model.threads, touching, periodicity);
  for (int i = 0; i + 1 < static_cast<int>(touching.row_start.size()); ++i)
    for (int p = touching.row_start[i]; p < touching.row_start[i + 1]; ++p) {
      const int j = touching.partner[p];
      const double overlap = spheres.radius[i] + spheres.radius[j] - periodicity.minimumImage(spheres.pos[j] - spheres.pos[i]).norm();
      const double fraction = overlap / std::min(spheres.radius[i], spheres.radius[j]);
      if (fraction > worst.fraction) worst = {fraction, spheres.body[i], spheres.body[j]};
    }
  for (int k = 0; k < wallCount(); ++k) {
    const Vec3& shift = s.walls.shift[k];
    for (int i = 0; i < spheres.count(); ++i) {
      Vec3 normal;
      const double fraction = s.walls.geometry[k].overlap(shift, spheres.pos[i], spheres.radius[i], normal) / spheres.radius[i];
      if (fraction > worst.fraction) worst = {fraction, spheres.body[i], -1 - k};
    }
  }
  return worst;
}

}  // namespace cubepack

namespace cubepack {

Simulation::DynamicState Simulation::dynamicState() const {
  const State& s = *s_;
  const Bodies& bodies = s.bodies;
  DynamicState d;
  d.time = s.time;
  d.step = s.step;
  d.stats = s.stats;
  d.x = bodies.x;
  d.v = bodies.v;
  d.L_body = bodies.L_body;
  d.F = bodies.F;
  d.T = bodies.T;
  d.F_contact = bodies.F_contact;
  d.q = bodies.q;
  d.forces_current = s.forces_current;
  d.pair_sphere_i = s.pairs.first;
  d.pair_sphere_j = s.pairs.list.partner;
  d.pair_history = s.pairs.history;
  d.wall_sphere = s.wall_contacts.sphere;
  d.wall_index = s.wall_contacts.wall;
  d.wall_history = s.wall_contacts.history;
  d.sphere_position_at_build = s.spheres.pos_at_build;
  d.wall_shift_at_build = s.walls.shift_at_build;
  d.skin_length = s.skin.length;
  d.lists_current = s.list_current;
  return d;
}

void Simulation::restoreDynamicState(const DynamicState& d) {
  State& s = *s_;
  Bodies& bodies = s.bodies;
  const std::size_t n = bodies.x.size();
  if (d.x.size() != n || d.v.size() != n || d.q.size() != n || d.L_body.size() != n || d.F.size() != n ||
      d.T.size() != n || d.F_contact.size() != n)
    throw std::invalid_argument("checkpoint does not match the job's bodies");
  s.time = d.time;
  s.step = d.step;
  moveWalls(s.walls, s.time);
  s.stats = d.stats;
  bodies.x = d.x;
  bodies.v = d.v;
  bodies.L_body = d.L_body;
  bodies.F = d.F;
  bodies.T = d.T;
  bodies.F_contact = d.F_contact;
  bodies.q = d.q;
  // The saved lists become the current ones, with where they were built, so they are rebuilt when they
  // would have been.
  const int spheres = s.spheres.count();
  const int walls = s.walls.count();
  const bool lists_fit = d.sphere_position_at_build.size() == std::size_t(spheres) &&
                         d.wall_shift_at_build.size() == std::size_t(walls);
  PairContacts& pairs = s.pairs;
  pairs.list.row_start.assign(spheres + 1, 0);
  pairs.list.partner = d.pair_sphere_j;
  for (std::size_t p = 0; p < d.pair_sphere_i.size(); ++p) {
    const int i = d.pair_sphere_i[p];
    if (i < 0 || i >= spheres || d.pair_sphere_j[p] < 0 || d.pair_sphere_j[p] >= spheres ||
        (p > 0 && i < d.pair_sphere_i[p - 1]))
      throw std::invalid_argument("checkpoint contact list does not fit the job's spheres");
    ++pairs.list.row_start[i + 1];
  }
  for (std::size_t c = 0; c < d.wall_sphere.size(); ++c)
    if (d.wall_sphere[c] < 0 || d.wall_sphere[c] >= spheres || d.wall_index[c] < 0 || d.wall_index[c] >= walls)
      throw std::invalid_argument("checkpoint wall contact does not fit the job's walls");
  for (int i = 0; i < spheres; ++i) pairs.list.row_start[i + 1] += pairs.list.row_start[i];
  pairs.first = d.pair_sphere_i;
  pairs.history = d.pair_history;
  preparePairs(s.spheres, pairs);
  WallContacts& wc = s.wall_contacts;
  wc.sphere = d.wall_sphere;
  wc.wall = d.wall_index;
  wc.history = d.wall_history;
  prepareWallContacts(s.spheres, wc);
  if (lists_fit && d.lists_current) {
    s.spheres.pos_at_build = d.sphere_position_at_build;
    s.walls.shift_at_build = d.wall_shift_at_build;
    s.skin.length = d.skin_length;
    buildIncidence(bodies, s.spheres, pairs, wc);
    s.list_current = true;
  } else {
    s.list_current = false;
  }
  s.spheres.bounds_known = false;  // the bodies' poses at the build are not in a checkpoint: place every sphere
  updateSpheres(bodies, s.spheres, s.team.get());                //   until the next build
  s.forces_current = d.forces_current;
}

}  // namespace cubepack
