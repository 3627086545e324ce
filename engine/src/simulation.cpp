#include "cubepack/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <stdexcept>

#include "simulation_state.hpp"

namespace cubepack {

Simulation::Simulation(const SimulationSettings& settings) : s_(std::make_unique<State>()) {
  if (!(settings.time_step > 0)) throw std::invalid_argument("time_step must be > 0");
  if (!(settings.skin > 0)) throw std::invalid_argument("skin must be > 0");
  s_->settings = settings;
  s_->particle_pair = pairParameters(settings.material, settings.material);
  s_->wall_pair = pairParameters(settings.material, settings.wall_material);
  s_->particle_pair.coulomb_on_total_normal = s_->wall_pair.coulomb_on_total_normal =
      settings.coulomb_limit == CoulombLimit::Total;
  s_->threads = settings.threads > 0 ? settings.threads : omp_get_num_procs();
  s_->periodicity = settings.periodicity;
  for (int k = 0; k < 3; ++k)
    if (settings.periodicity.periodic[k] && !(settings.periodicity.length[k] > 0))
      throw std::invalid_argument("periodic length must be > 0");
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

int Simulation::addShape(const ShapeTemplate& shape) {
  if (!(shape.mass > 0) || !(shape.inertia.minCoeff() > 0)) throw std::invalid_argument("shape without mass or inertia");
  s_->shapes.push_back(shape);
  return static_cast<int>(s_->shapes.size()) - 1;
}

int Simulation::addBody(const BodyInit& body) {
  State& s = *s_;
  if (body.shape < 0 || body.shape >= static_cast<int>(s.shapes.size())) throw std::invalid_argument("unknown shape id");
  const ShapeTemplate& t = s.shapes[body.shape];
  const int b = s.bodyCount();
  s.shape.push_back(body.shape);
  s.inv_mass.push_back(1.0 / t.mass);
  s.inv_inertia.push_back(t.inertia.cwiseInverse());
  s.isotropic.push_back(t.inertia.maxCoeff() - t.inertia.minCoeff() <= 1e-12 * t.inertia.maxCoeff());
  s.x.push_back(body.position);
  s.v.push_back(body.velocity);
  s.q.push_back(Quat::Identity());
  s.L_body.push_back(Vec3::Zero());
  s.w.push_back(Vec3::Zero());
  s.F.push_back(Vec3::Zero());
  s.T.push_back(Vec3::Zero());
  s.F_contact.push_back(Vec3::Zero());
  for (std::size_t k = 0; k < t.centres.size(); ++k) {
    if (!t.surface[k]) continue;
    s.s_body.push_back(b);
    s.s_element.push_back(static_cast<int>(k));
    s.s_local.push_back(t.centres[k]);
    s.s_radius.push_back(t.radii[k]);
    s.s_pos.push_back(body.position);
    s.s_pos_at_build.push_back(body.position);
  }
  s.sphere_begin.push_back(s.sphereCount());
  for (std::size_t k = 0; k < t.radii.size(); ++k)
    if (t.surface[k]) {
      s.min_sphere_radius = std::min(s.min_sphere_radius, t.radii[k]);
      s.max_sphere_radius = std::max(s.max_sphere_radius, t.radii[k]);
    }
  const double r_min = s.min_sphere_radius, r_max = s.max_sphere_radius;
  s.base_skin = s.skin_length = s.settings.skin * r_min;
  s.max_skin = std::max(s.base_skin, 2 * r_min);
  for (int k = 0; k < 3; ++k)
    if (s.periodicity.periodic[k] && s.periodicity.length[k] < 2 * (2 * r_max + s.max_skin))
      throw std::invalid_argument("periodic length shorter than twice the contact range");
  setBodyState(b, body.position, body.orientation, body.velocity, body.angular_velocity);
  return b;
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
  s_->walls.push_back(w);
  moveWalls(*s_);
  s_->list_current = false;
  s_->forces_current = false;
  return static_cast<int>(s_->walls.size()) - 1;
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
  s_->walls.push_back(w);
  moveWalls(*s_);
  s_->list_current = false;
  s_->forces_current = false;
  return static_cast<int>(s_->walls.size()) - 1;
}

void Simulation::setContainerMotion(const ContainerMotion& motion) {
  ContainerMotion m = motion;
  for (SinusoidalMotion& term : m.terms) term = checkedMotion(term);
  s_->container = m;
  moveWalls(*s_);
  s_->forces_current = false;
}

const ContainerMotion& Simulation::containerMotion() const { return s_->container; }

void Simulation::setBodyState(int b, const Vec3& position, const Quat& orientation, const Vec3& velocity,
                              const Vec3& angular_velocity) {
  State& s = *s_;
  const ShapeTemplate& t = s.shapes[s.shape[b]];
  s.x[b] = position;
  s.v[b] = velocity;
  s.q[b] = (orientation.normalized() * t.shape_to_principal.conjugate()).normalized();
  // L in the principal frame = I * (R^T omega).
  s.L_body[b] = t.inertia.cwiseProduct(s.q[b].conjugate() * angular_velocity);
  s.w[b] = angular_velocity;
  s.forces_current = false;
  s.list_current = false;
}

double Simulation::time() const { return s_->time; }
long Simulation::stepCount() const { return s_->step; }
const SimulationSettings& Simulation::settings() const { return s_->settings; }
const StepStats& Simulation::stats() const { return s_->stats; }
int Simulation::bodyCount() const { return s_->bodyCount(); }
int Simulation::wallCount() const { return static_cast<int>(s_->walls.size()); }
int Simulation::shapeCount() const { return static_cast<int>(s_->shapes.size()); }
const ShapeTemplate& Simulation::shape(int id) const { return s_->shapes.at(id); }
int Simulation::bodyShape(int b) const { return s_->shape.at(b); }
double Simulation::bodyMass(int b) const { return 1.0 / s_->inv_mass.at(b); }
Vec3 Simulation::position(int b) const { return s_->x.at(b); }
Quat Simulation::orientation(int b) const { return s_->q.at(b) * s_->shapes[s_->shape[b]].shape_to_principal; }
Vec3 Simulation::velocity(int b) const { return s_->v.at(b); }
Vec3 Simulation::angularVelocity(int b) const {
  return s_->q.at(b) * s_->L_body[b].cwiseProduct(s_->inv_inertia[b]);
}
Vec3 Simulation::angularMomentum(int b) const { return s_->q.at(b) * s_->L_body[b]; }
Vec3 Simulation::contactForce(int b) const { return s_->F_contact.at(b); }
Vec3 Simulation::contactTorque(int b) const { return s_->T.at(b); }

Vec3 Simulation::wallDisplacement(int k, double t) const { return s_->wallDisplacement(k, t); }

double Simulation::kineticEnergy() const {
  const State& s = *s_;
  double e = 0;
  for (int b = 0; b < s.bodyCount(); ++b)
    e += 0.5 * s.v[b].squaredNorm() / s.inv_mass[b] + 0.5 * s.L_body[b].cwiseAbs2().dot(s.inv_inertia[b]);
  return e;
}

double Simulation::potentialEnergy() const {
  const State& s = *s_;
  double e = 0;
  for (int b = 0; b < s.bodyCount(); ++b) e -= s.settings.gravity.dot(s.x[b]) / s.inv_mass[b];
  return e;
}

std::vector<ContactRecord> Simulation::contacts() const {
  const State& s = *s_;
  std::vector<ContactRecord> out;
  for (std::size_t p = 0; p < s.pair_out.size(); ++p) {
    if (!(s.pair_out[p].overlap > 0)) continue;
    const int i = s.pair_i[p], j = s.pairs.partner[p];
    ContactRecord c;
    c.body_i = s.s_body[i];
    c.body_j = s.s_body[j];
    c.sphere_i = s.s_element[i];
    c.sphere_j = s.s_element[j];
    c.normal = s.periodicity.minimumImage(s.s_pos[j] - s.s_pos[i]).normalized();
    c.overlap = s.pair_out[p].overlap;
    c.point = s.s_pos[i] + (s.s_radius[i] - 0.5 * c.overlap) * c.normal;
    c.force = s.pair_out[p].force_i;
    out.push_back(c);
  }
  for (std::size_t k = 0; k < s.wc_out.size(); ++k) {
    if (!(s.wc_out[k].overlap > 0)) continue;
    const int i = s.wc_sphere[k];
    ContactRecord c;
    c.body_i = s.s_body[i];
    c.body_j = -1 - s.wc_wall[k];
    c.sphere_i = s.s_element[i];
    c.overlap = s.walls[s.wc_wall[k]].overlap(s.wall_shift_now[s.wc_wall[k]], s.s_pos[i], s.s_radius[i], c.normal);
    c.point = s.s_pos[i] + (s.s_radius[i] - 0.5 * c.overlap) * c.normal;
    c.force = s.wc_out[k].force_i;
    out.push_back(c);
  }
  return out;
}

Simulation::Overlap Simulation::largestOverlap() {
  State& s = *s_;
  updateSpheres(s);
  Overlap worst;
  PairList touching;
  buildPairList(s.s_pos, s.s_radius, s.s_body, 0.0, s.threads, touching, s.periodicity);
  for (int i = 0; i + 1 < static_cast<int>(touching.row_start.size()); ++i)
    for (int p = touching.row_start[i]; p < touching.row_start[i + 1]; ++p) {
      const int j = touching.partner[p];
      const double overlap = s.s_radius[i] + s.s_radius[j] - s.periodicity.minimumImage(s.s_pos[j] - s.s_pos[i]).norm();
      const double fraction = overlap / std::min(s.s_radius[i], s.s_radius[j]);
      if (fraction > worst.fraction) worst = {fraction, s.s_body[i], s.s_body[j]};
    }
  for (int k = 0; k < wallCount(); ++k) {
    const Vec3& shift = s.wall_shift_now[k];
    for (int i = 0; i < s.sphereCount(); ++i) {
      Vec3 normal;
      const double fraction = s.walls[k].overlap(shift, s.s_pos[i], s.s_radius[i], normal) / s.s_radius[i];
      if (fraction > worst.fraction) worst = {fraction, s.s_body[i], -1 - k};
    }
  }
  return worst;
}

}  // namespace cubepack

namespace cubepack {

Simulation::DynamicState Simulation::dynamicState() const {
  const State& s = *s_;
  DynamicState d;
  d.time = s.time;
  d.step = s.step;
  d.stats = s.stats;
  d.x = s.x;
  d.v = s.v;
  d.L_body = s.L_body;
  d.F = s.F;
  d.T = s.T;
  d.F_contact = s.F_contact;
  d.q = s.q;
  d.forces_current = s.forces_current;
  d.pair_sphere_i = s.pair_i;
  d.pair_sphere_j = s.pairs.partner;
  d.pair_history = s.pair_history;
  d.wall_sphere = s.wc_sphere;
  d.wall_index = s.wc_wall;
  d.wall_history = s.wc_history;
  d.sphere_position_at_build = s.s_pos_at_build;
  d.wall_shift_at_build = s.wall_shift_at_build;
  d.skin_length = s.skin_length;
  d.lists_current = s.list_current;
  return d;
}

void Simulation::restoreDynamicState(const DynamicState& d) {
  State& s = *s_;
  const std::size_t n = s.x.size();
  if (d.x.size() != n || d.v.size() != n || d.q.size() != n || d.L_body.size() != n || d.F.size() != n ||
      d.T.size() != n || d.F_contact.size() != n)
    throw std::invalid_argument("checkpoint does not match the job's bodies");
  s.time = d.time;
  s.step = d.step;
  moveWalls(s);
  s.stats = d.stats;
  s.x = d.x;
  s.v = d.v;
  s.L_body = d.L_body;
  s.F = d.F;
  s.T = d.T;
  s.F_contact = d.F_contact;
  s.q = d.q;
  // The saved lists become the current ones, with where they were built, so they are rebuilt when they
  // would have been.
  const int spheres = s.sphereCount();
  const bool lists_fit = d.sphere_position_at_build.size() == std::size_t(spheres) &&
                         d.wall_shift_at_build.size() == s.walls.size();
  s.pairs.row_start.assign(spheres + 1, 0);
  s.pairs.partner = d.pair_sphere_j;
  for (std::size_t p = 0; p < d.pair_sphere_i.size(); ++p) {
    const int i = d.pair_sphere_i[p];
    if (i < 0 || i >= spheres || d.pair_sphere_j[p] < 0 || d.pair_sphere_j[p] >= spheres ||
        (p > 0 && i < d.pair_sphere_i[p - 1]))
      throw std::invalid_argument("checkpoint contact list does not fit the job's spheres");
    ++s.pairs.row_start[i + 1];
  }
  for (std::size_t c = 0; c < d.wall_sphere.size(); ++c)
    if (d.wall_sphere[c] < 0 || d.wall_sphere[c] >= spheres || d.wall_index[c] < 0 ||
        d.wall_index[c] >= static_cast<int>(s.walls.size()))
      throw std::invalid_argument("checkpoint wall contact does not fit the job's walls");
  for (int i = 0; i < spheres; ++i) s.pairs.row_start[i + 1] += s.pairs.row_start[i];
  s.pair_i = d.pair_sphere_i;
  s.pair_history = d.pair_history;
  s.pair_out.assign(s.pair_i.size(), ContactOutput{});
  s.wc_sphere = d.wall_sphere;
  s.wc_wall = d.wall_index;
  s.wc_history = d.wall_history;
  s.wc_out.assign(s.wc_sphere.size(), ContactOutput{});
  if (lists_fit && d.lists_current) {
    s.s_pos_at_build = d.sphere_position_at_build;
    s.wall_shift_at_build = d.wall_shift_at_build;
    s.skin_length = d.skin_length;
    buildIncidence(s);
    s.list_current = true;
  } else {
    s.list_current = false;
  }
  updateSpheres(s);
  s.forces_current = d.forces_current;
}

}  // namespace cubepack
