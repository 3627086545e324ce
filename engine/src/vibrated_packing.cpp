#include "cubepack/vibrated_packing.hpp"

#include <cassert>
#include <cmath>
#include <random>
#include <stdexcept>

#include "cubepack/random_insertion.hpp"

namespace cubepack {

const char* phaseName(Phase phase) {
  switch (phase) {
    case Phase::Pour: return "pour";
    case Phase::Vibrate: return "vibrate";
    case Phase::Relax: return "relax";
    case Phase::Done: return "done";
  }
  return "?";
}

void resolveVibration(VibrationSettings& v, double g, VibrationGiven given) {
  assert(g > 0);
  if (given == VibrationGiven::AmplitudeGamma) {
    assert(v.amplitude > 0 && v.gamma > 0);
    v.frequency = std::sqrt(v.gamma * g / v.amplitude) / (2 * kPi);
  }
  const double omega = 2 * kPi * v.frequency;
  if (given == VibrationGiven::FrequencyGamma) v.amplitude = v.gamma * g / (omega * omega);
  if (given == VibrationGiven::AmplitudeFrequency) v.gamma = v.amplitude * omega * omega / g;
}

double pourMaxSpeed(const PackingJob& job, double insertion_height) {
  const double g = job.simulation.gravity.norm();
  const double fall = std::sqrt(job.pour.drop_speed * job.pour.drop_speed + 2 * g * std::max(0.0, insertion_height));
  const double shake = job.vibration.amplitude * 2 * kPi * job.vibration.frequency;
  // The fall sets the pour's speeds, the container's stroke the vibration's (a wall meeting a body moving the
  // other way at up to 2 A omega): the larger of the two, so that a vibration gentler than the fall leaves the
  // time step, and with it the pour, exactly as it is for any other such vibration.
  return std::max(fall, 2 * shake);
}

double freeFallTime(const PourSettings& pour, double g, double height) {
  const double v0 = pour.drop_speed;
  return (std::sqrt(v0 * v0 + 2 * g * std::max(0.0, height)) - v0) / g;
}

namespace {

// The particle size a: the cube's edge, or the bounding diameter of other shapes.
double lengthScale(const ShapeTemplate& t) {
  const auto type = t.spec.type;
  if (type == ShapeSpec::Type::Cube || type == ShapeSpec::Type::Cuboid) return t.spec.sides.maxCoeff();
  return 2 * t.bounding_radius;
}

// The section of the container a batch of the pour goes into, from height `base` (m) up.
InsertionRegion pourRegion(const PackingJob& job, double a, double base) {
  const ContainerSpec& c = job.container;
  InsertionRegion region;
  if (c.type == ContainerSpec::Type::Cylinder) {
    region.lo = Vec3(-c.diameter / 2, -c.diameter / 2, 0);
    region.hi = Vec3(c.diameter / 2, c.diameter / 2, 0);
    region.cylinder_radius = c.diameter / 2;
  } else {
    region.lo = Vec3(-c.width / 2, -c.depth / 2, 0);
    region.hi = Vec3(c.width / 2, c.depth / 2, 0);
  }
  region.lo.z() = region.hi.z() = base;
  region.fill_fraction = job.pour.fill_fraction;
  // A batch fills one slab of its layer's height, so that every lowest point lies within the layer.
  if (job.pour.method == PourMethod::Batches) region.slab_height = job.pour.batch_height * a;
  return region;
}

// The particles of a batch: the whole count in a column, else as many as fill one layer.
int particlesPerBatch(const PackingJob& job, const ShapeTemplate& shape, double a) {
  if (job.pour.method == PourMethod::Column) return job.count;
  return std::min(job.count, slabCapacity(shape, pourRegion(job, a, 0)));
}

// Batch `batch`'s poses, its lowest points from `base` up. Each batch draws from its own stream of (seed, batch),
// so a batch does not depend on when it is released; the column's one batch keeps the seed's own stream.
std::vector<BodyInit> batchPoses(const PackingJob& job, const ShapeTemplate& shape, double a, int batch_size,
                                 int batch, double base) {
  const int count = std::min(batch_size, job.count - batch * batch_size);
  std::mt19937_64 rng(job.seed);
  if (job.pour.method == PourMethod::Batches) {
    std::seed_seq stream{static_cast<std::uint32_t>(job.seed), static_cast<std::uint32_t>(job.seed >> 32),
                         static_cast<std::uint32_t>(batch)};
    rng.seed(stream);
  }
  std::vector<BodyInit> bodies = randomInsertion(shape, 0, count, pourRegion(job, a, base), rng);
  for (BodyInit& b : bodies) b.velocity = Vec3(0, 0, -job.pour.drop_speed);
  return bodies;
}

// The simulation with its walls and the pour's first batch, the time step resolved into `job`.
Simulation buildSimulation(PackingJob& job) {
  if (job.count < 1) throw std::invalid_argument("particle.count: must be >= 1");
  const ShapeTemplate shape = makeTemplate(job.particle, job.simulation.material.density, job.mass_model);
  const double a = lengthScale(shape);
  const ContainerSpec& c = job.container;
  const bool column = job.pour.method == PourMethod::Column;
  const double base = c.floor_z + (column ? job.pour.floor_gap : job.pour.drop_height) * a;
  const std::vector<BodyInit> bodies = batchPoses(job, shape, a, particlesPerBatch(job, shape, a), 0, base);
  // The fall that sets the time step: from the top of the column, or a batch's fall, whatever the count.
  double fall = batchFallHeight(job.pour) * a;
  if (column) {
    double top = c.floor_z;
    for (const BodyInit& b : bodies) top = std::max(top, b.position.z());
    fall = top - c.floor_z;
  }

  if (!(job.simulation.time_step > 0))
    job.simulation.time_step =
        autoTimeStep({shape}, job.simulation.material, job.simulation.wall_material, pourMaxSpeed(job, fall));
  if (c.type == ContainerSpec::Type::Periodic) {
    job.simulation.periodicity.periodic[0] = job.simulation.periodicity.periodic[1] = true;
    job.simulation.periodicity.lo = Vec3(-c.width / 2, -c.depth / 2, 0);
    job.simulation.periodicity.length = Vec3(c.width, c.depth, 1);
  }
  Simulation sim(job.simulation);
  sim.addShape(shape);
  for (const BodyInit& b : bodies) sim.addBody(b);
  sim.addWall(PlaneWall{Vec3(0, 0, c.floor_z), Vec3::UnitZ(), {}});
  if (c.type == ContainerSpec::Type::Box) {
    sim.addWall(PlaneWall{Vec3(-c.width / 2, 0, 0), Vec3::UnitX(), {}});
    sim.addWall(PlaneWall{Vec3(c.width / 2, 0, 0), -Vec3::UnitX(), {}});
    sim.addWall(PlaneWall{Vec3(0, -c.depth / 2, 0), Vec3::UnitY(), {}});
    sim.addWall(PlaneWall{Vec3(0, c.depth / 2, 0), -Vec3::UnitY(), {}});
  } else if (c.type == ContainerSpec::Type::Cylinder) {
    sim.addWall(CylinderWall{Vec3(0, 0, c.floor_z), Vec3::UnitZ(), c.diameter / 2, {}});
  }
  return sim;
}

}  // namespace

VibratedPacking::VibratedPacking(const PackingJob& job) : job_(job), sim_(buildSimulation(job_)) {
  length_scale_ = lengthScale(sim_.shape(0));
  batch_size_ = particlesPerBatch(job_, sim_.shape(0), length_scale_);
  batch_count_ = (job_.count + batch_size_ - 1) / batch_size_;
  const double period_steps = 1.0 / (job_.vibration.frequency * job_.simulation.time_step);
  progress_every_ = job_.progress_every > 0 ? job_.progress_every : std::max(1L, std::lround(period_steps / 10));
  pour_progress_every_ = job_.progress_every > 0
                             ? job_.progress_every
                             : std::max(1L, std::lround(kPourRecordInterval / job_.simulation.time_step));
}

double VibratedPacking::bedTop() const {
  double top = job_.container.floor_z;
  for (int b = 0; b < sim_.bodyCount(); ++b)
    top = std::max(top, verticalExtent(sim_.shape(sim_.bodyShape(b)), sim_.position(b), sim_.orientation(b)).high);
  return top;
}

// Batch `batch` into the running simulation, its lowest points from `base` up.
void VibratedPacking::addBatch(int batch, double base) {
  sim_.addBodiesInFlight(batchPoses(job_, particle(), length_scale_, batch_size_, batch, base));
}

// The next batch may go once the last one's free fall is over and the bed has calmed (its kinetic energy per
// particle of that batch below batch_energy m g a), or batch_max_time after the last release regardless.
bool VibratedPacking::batchReady() const {
  const PourSettings& pour = job_.pour;
  const double g = job_.simulation.gravity.norm();
  const double since = sim_.time() - state_.batch_release_time;
  if (since >= pour.batch_max_time) return true;
  if (since < freeFallTime(pour, g, batchFallHeight(pour) * length_scale_)) return false;
  const int last = std::min(batch_size_, job_.count - (state_.batches_released - 1) * batch_size_);
  return sim_.kineticEnergy() / last < pour.batch_energy * particle().mass * g * length_scale_;
}

void VibratedPacking::enterPhase(Phase next) {
  state_.phase = next;
  state_.phase_start = sim_.time();
  if (next == Phase::Vibrate) {
    state_.vibration_start = sim_.time();
    state_.vibration_end = state_.vibration_start + job_.vibration.duration();
    applyContainerMotion();
  }
}

// The container moves as a whole from vibration_start for the given cycles, then stops where it is (at rest,
// since the motion has whole periods).
void VibratedPacking::applyContainerMotion() {
  const VibrationSettings& v = job_.vibration;
  ContainerMotion motion;
  motion.start = state_.vibration_start;
  motion.end = state_.vibration_end;
  auto term = [&](const Vec3& axis, double phase) {
    SinusoidalMotion m;
    m.axis = axis;
    m.amplitude = v.amplitude;
    m.frequency = v.frequency;
    m.phase = phase;
    motion.terms.push_back(m);
  };
  switch (v.axis) {
    case VibrationAxis::X: term(Vec3::UnitX(), 0); break;
    case VibrationAxis::Y: term(Vec3::UnitY(), 0); break;
    case VibrationAxis::Z: term(Vec3::UnitZ(), 0); break;
    case VibrationAxis::XYZ:
      for (int k = 0; k < 3; ++k) term(Vec3::Unit(k), v.phases[k]);
      break;
  }
  sim_.setContainerMotion(motion);
}

bool VibratedPacking::settled(const SettleCriterion& c, double since) const {
  const double elapsed = sim_.time() - since;
  if (elapsed < c.min_time) return false;
  const double scale = particle().mass * job_.simulation.gravity.norm() * length_scale_;
  return sim_.kineticEnergy() / sim_.bodyCount() < c.energy * scale;
}

ProgressRecord VibratedPacking::advance() { return *advance({}); }

std::optional<ProgressRecord> VibratedPacking::advance(const std::function<bool()>& stop_requested) {
  // The pour keeps its own cadence, so that its records and the step it ends on do not depend on the vibration.
  const long every = state_.phase == Phase::Pour ? pour_progress_every_ : progress_every_;
  long& k = state_.steps_since_record;
  while (k < every && !done()) {
    if (stop_requested && stop_requested()) return std::nullopt;
    sim_.step();
    ++k;
    const double elapsed = sim_.time() - state_.phase_start;
    const Phase before = state_.phase;
    // Phase ends are checked every step for vibration (a time) and at the record cadence for settling (an
    // energy sum over all bodies).
    switch (state_.phase) {
      case Phase::Pour: {
        // Batches are released at the record cadence (the test sums the kinetic energy); the pour settles from
        // the last release on.
        if (state_.batches_released < batch_count_) {
          if (k == every && batchReady()) {
            addBatch(state_.batches_released, bedTop() + job_.pour.drop_height * length_scale_);
            ++state_.batches_released;
            state_.batch_release_time = sim_.time();
          }
          break;
        }
        const double settling = sim_.time() - state_.batch_release_time;
        if ((k == every && settled(job_.pour.settle, state_.batch_release_time)) || settling >= job_.pour.settle.max_time) {
          state_.settle_timed_out |= settling >= job_.pour.settle.max_time;
          enterPhase(Phase::Vibrate);
        }
        break;
      }
      case Phase::Vibrate:
        if (sim_.time() >= state_.vibration_end - 0.5 * job_.simulation.time_step) enterPhase(Phase::Relax);
        break;
      case Phase::Relax:
        if ((k == every && settled(job_.relax, state_.phase_start)) || elapsed >= job_.relax.max_time) {
          state_.settle_timed_out |= elapsed >= job_.relax.max_time;
          enterPhase(Phase::Done);
        }
        break;
      case Phase::Done: break;
    }
    if (state_.phase != before) break;
  }
  k = 0;
  return probe();
}

Snapshot VibratedPacking::snapshot() const {
  return takeSnapshot(sim_, job_.container, sim_.containerMotion().displacement(sim_.time()));
}

ProgressRecord VibratedPacking::probe() const {
  const Snapshot snap = snapshot();
  ProgressRecord r;
  r.step = sim_.stepCount();
  r.time = sim_.time();
  r.phase = state_.phase;
  r.kinetic_energy = sim_.kineticEnergy();
  r.container_displacement = snap.container_offset;
  const analysis::BedHeight bed = analysis::bedHeight(snap, length_scale_, {}, job_.simulation.threads);
  r.bed_height = bed.height;
  const analysis::SamplingRegion region = analysis::samplingRegion(snap, bed.height, length_scale_);
  analysis::DensitySettings density;
  density.samples = job_.probe_samples;
  density.seed = static_cast<std::uint64_t>(r.step) + 1;
  const analysis::PackingDensity d = analysis::packingDensity(snap, region, density, job_.simulation.threads);
  r.density = d.solid;
  r.density_error = d.solid_error;
  r.mean_cn = analysis::coordination(snap, region).mean_in_region;
  return r;
}

analysis::PackingAnalysis VibratedPacking::analyze(const analysis::AnalysisSettings& settings) const {
  return analysis::analyzePacking(snapshot(), settings);
}

void VibratedPacking::restore(const ProtocolState& protocol, const Simulation::DynamicState& dynamics) {
  if (protocol.batches_released < 1 || protocol.batches_released > batch_count_ ||
      protocol.batches_released < state_.batches_released)
    throw std::invalid_argument("checkpoint holds " + std::to_string(protocol.batches_released) +
                                " batches of the pour, the job " + std::to_string(batch_count_));
  // The batches released by then, at any height: the checkpoint's dynamics put them where they were.
  for (int batch = state_.batches_released; batch < protocol.batches_released; ++batch)
    addBatch(batch, job_.container.floor_z);
  state_ = protocol;
  if (state_.vibration_start >= 0) applyContainerMotion();
  sim_.restoreDynamicState(dynamics);  // last: it also says whether the saved forces are current
}

}  // namespace cubepack
