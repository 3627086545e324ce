#pragma once
// The vibrated-packing protocol (docs/physics.md §5): pour -> vibrate -> relax, with a progress record every few
// steps. Knows nothing of files: the job runner writes what it reports.
#include <array>
#include <cstdint>
#include <functional>
#include <optional>

#include "cubepack/analysis/packing_analysis.hpp"
#include "cubepack/container.hpp"
#include "cubepack/shape.hpp"
#include "cubepack/simulation.hpp"
#include "cubepack/snapshot.hpp"

namespace cubepack {

/// When a bed counts as settled: the mean kinetic energy per particle below `energy` x m g a, and at least
/// `min_time` in the phase; at `max_time` the phase ends regardless (and says so).
struct SettleCriterion {
  double energy = 1e-6;    ///< kinetic energy per particle / (m g a) (-)
  double min_time = 0.2;   ///< (s)
  double max_time = 20;    ///< (s)
};

/// How the particles are poured (docs/physics.md §5).
enum class PourMethod {
  Column,   ///< all at once, into one column whose height grows with the count
  Batches,  ///< layer by layer, each just above the bed, so the impact speed does not grow with the count
};

struct PourSettings {
  PourMethod method = PourMethod::Column;
  double fill_fraction = 0.25;   ///< solid fraction of the insertion region (-)
  double floor_gap = 0.5;        ///< column: lowest insertion height above the floor, in particle sizes a (-)
  double drop_speed = 0;         ///< initial downward speed of the inserted particles (m/s)
  double drop_height = 2;        ///< batches: gap between the bed top and a batch's lowest point, in a (-)
  double batch_height = 2;       ///< batches: height of the layer each batch fills, in a (-)
  double batch_energy = 0.1;     ///< batches: the next is released below this kinetic energy per particle of
                                 ///< the last batch, in m g a (-), once that batch's free fall is over
  double batch_max_time = 1;     ///< batches: released anyway this long after the last one (s)
  SettleCriterion settle;        ///< after the last batch's release
};

enum class VibrationAxis { X, Y, Z, XYZ };

/// Which two of amplitude A, frequency f and intensity gamma = A (2 pi f)^2 / g a job gives; the third follows.
enum class VibrationGiven { FrequencyGamma, AmplitudeFrequency, AmplitudeGamma };

struct VibrationSettings {
  VibrationAxis axis = VibrationAxis::Z;
  double frequency = 50;         ///< f (Hz)
  double amplitude = 0;          ///< A (m); the job gives two of A, f, gamma and the third follows
  double gamma = 2;              ///< intensity A (2 pi f)^2 / g (-)
  double cycles = 100;           ///< vibration time in periods 1/f (-)
  std::array<double, 3> phases{0, 2.0943951023931953, 4.1887902047863905};  ///< of x, y, z for XYZ (rad)

  /// How long the container moves: cycles / f (s).
  [[nodiscard]] double duration() const { return cycles / frequency; }
};

struct PackingJob {
  ShapeSpec particle;                        ///< the particle shape
  MassModel mass_model = MassModel::Union;
  int count = 500;                           ///< particles (-)
  ContainerSpec container;
  PourSettings pour;
  VibrationSettings vibration;
  SettleCriterion relax{1e-6, 0.1, 20};
  SimulationSettings simulation;             ///< materials, gravity, time step (fixed here), threads
  std::uint64_t seed = 1;                    ///< insertion positions and orientations
  long progress_every = 0;                   ///< steps between progress records; 0: ten per vibration cycle
                                             ///< (and one every kPourRecordInterval while pouring)
  long probe_samples = 20000;                ///< density sample points of a progress record (-)
};

/// While pouring, a job whose progress_every is 0 records its progress this often (s of simulated time): ten
/// records per cycle of a 50 Hz vibration, but fixed, so the pour is the same whatever the vibration.
inline constexpr double kPourRecordInterval = 0.002;

enum class Phase { Pour, Vibrate, Relax, Done };
[[nodiscard]] const char* phaseName(Phase phase);

/// One progress record (docs/physics.md §6).
struct ProgressRecord {
  long step = 0;
  double time = 0;                   ///< (s)
  Phase phase = Phase::Pour;
  double density = 0;                ///< true-cube solid fraction of the sampling region (-)
  double density_error = 0;          ///< its standard error (-)
  double mean_cn = 0;                ///< mean coordination number in the sampling region (-)
  double kinetic_energy = 0;         ///< total (J)
  double bed_height = 0;             ///< above the floor (m)
  Vec3 container_displacement = Vec3::Zero();  ///< (m)
};

/// What a checkpoint holds besides the simulation's dynamic state.
struct ProtocolState {
  Phase phase = Phase::Pour;
  double phase_start = 0;            ///< time the current phase began (s)
  double vibration_start = -1;       ///< time the container began to move (s); < 0 before
  double vibration_end = -1;         ///< time it stops (s)
  bool settle_timed_out = false;     ///< a phase ended at its max_time, not settled
  long steps_since_record = 0;       ///< steps taken towards the next progress record (a stop may come between)
  int batches_released = 1;          ///< batches of the pour in the simulation (a column pour is one batch)
  double batch_release_time = 0;     ///< time the last of them was released (s)
};

class VibratedPacking {
 public:
  /// Builds the container and inserts the particles; throws std::invalid_argument on an impossible job.
  explicit VibratedPacking(const PackingJob& job);

  /// Run to the next progress record: `progress_every` steps, or fewer when the phase changes. The record
  /// of a phase change is taken at the first step of the new phase.
  ProgressRecord advance();
  /// As advance(), but `stop_requested` is asked before every step: when it says stop, nothing is recorded and
  /// the state is left mid-way (a checkpoint of it goes on to the same record as an uninterrupted run).
  std::optional<ProgressRecord> advance(const std::function<bool()>& stop_requested);
  /// Measure the current state.
  ProgressRecord probe() const;

  Phase phase() const { return state_.phase; }
  bool done() const { return state_.phase == Phase::Done; }
  const PackingJob& job() const { return job_; }
  const Simulation& simulation() const { return sim_; }
  const ShapeTemplate& particle() const { return sim_.shape(0); }
  long progressEvery() const { return progress_every_; }          ///< steps between records, after the pour
  double particleSize() const { return length_scale_; }           ///< the particle size a (m)
  int batchCount() const { return batch_count_; }                  ///< batches of the pour (1 for a column)
  int batchSize() const { return batch_size_; }                    ///< particles of each but perhaps the last
  Snapshot snapshot() const;
  analysis::PackingAnalysis analyze(const analysis::AnalysisSettings& settings) const;

  ProtocolState protocolState() const { return state_; }
  void restore(const ProtocolState& protocol, const Simulation::DynamicState& dynamics);

 private:
  void enterPhase(Phase next);
  void applyContainerMotion();
  bool settled(const SettleCriterion& c, double since) const;
  bool batchReady() const;
  double bedTop() const;
  void addBatch(int batch, double base);

  PackingJob job_;
  Simulation sim_;
  ProtocolState state_;
  long progress_every_ = 1;
  long pour_progress_every_ = 1;
  double length_scale_ = 0;
  int batch_count_ = 1;
  int batch_size_ = 0;
};

/// Fill in the third of amplitude, frequency and gamma from the two `given`, for gravity g (m/s^2). The job's
/// validation has checked that the two given are > 0 and g > 0.
void resolveVibration(VibrationSettings& v, double g, VibrationGiven given);

/// The largest speed a pour and vibration reach, for the automatic time step (m/s): the larger of the fall
/// from the top of the insertion region and twice the container's peak speed.
[[nodiscard]] double pourMaxSpeed(const PackingJob& job, double insertion_height);

/// The height a batch of a pour in batches falls, its lowest point onto the bed top: drop_height +
/// batch_height, in particle sizes a (-).
[[nodiscard]] inline double batchFallHeight(const PourSettings& pour) { return pour.drop_height + pour.batch_height; }

/// How long a body takes to fall `height` (m) from the pour's drop speed under gravity g (s).
[[nodiscard]] double freeFallTime(const PourSettings& pour, double g, double height);

}  // namespace cubepack
