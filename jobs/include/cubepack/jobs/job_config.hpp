#pragma once
// A job as its JSON file gives it, read into one typed job with every default filled in, and written back.
//
// Two kinds of job (docs/architecture.md, "A job"): a vibrated-packing job (sections particle, container, pour,
// vibration, relax, output), and an explicit-body job, which lists bodies and walls and runs for a duration,
// recording trajectory.csv. A job that has a "bodies" key is an explicit-body job. Each kind holds the engine's
// own types (PackingJob, SimulationSettings, ShapeSpec, ...), filled once by the parser; every rule a user can
// break is checked here, with the path of the field, so the engine only asserts its invariants.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "cubepack/render/packing_image.hpp"
#include "cubepack/shape.hpp"
#include "cubepack/simulation.hpp"
#include "cubepack/types.hpp"
#include "cubepack/vibrated_packing.hpp"
#include "cubepack/wall.hpp"

namespace cubepack {

/// One body of an explicit-body job.
struct BodyConfig {
  ShapeSpec shape;                              ///< its shape; sphere_radius always filled in (m)
  Vec3 position = Vec3::Zero();                 ///< centre of mass (m)
  Quat orientation = Quat::Identity();          ///< shape frame -> world, unit (-)
  Vec3 velocity = Vec3::Zero();                 ///< (m/s)
  Vec3 angular_velocity = Vec3::Zero();         ///< world frame (rad/s)
};

/// What is written to trajectory.csv.
struct RecordConfig {
  int every_steps = 100;  ///< one record every this many steps, plus step 0 and the last step (-)
};

/// The pictures of a vibrated-packing job: packing.png as `image` says, packing_orientation.png and
/// packing_cn.png of the same size, and, when asked, one per snapshot.
struct PictureOutput {
  render::PackingImageSettings image;
  bool snapshots = false;         ///< also packing_NNNN.png beside each snapshot packing_NNNN.vtu
};

/// What a vibrated-packing job writes besides its results. (How often it records progress, and how many
/// points a record samples, are the protocol's: PackingJob::progress_every and probe_samples.)
struct OutputConfig {
  double checkpoint_every = 120;  ///< wall time between checkpoints (s); 0: only when stopped
  int snapshots_every_cycles = 10;  ///< vibration cycles between snapshots packing_NNNN.vtu (-); 0: only at the
                                    ///< end of the pour and at the end
  PictureOutput png;
};

/// How the job file gave its vibration, so job.json says it the same way: which two of amplitude, frequency
/// and gamma, and whether its length was a number of cycles or a duration (s).
struct VibrationInput {
  VibrationGiven given = VibrationGiven::FrequencyGamma;
  std::optional<double> duration;  ///< (s); when given, it set PackingJob::vibration.cycles
};

/// A vibrated-packing job (docs/physics.md §4-5): the engine's job, its vibration complete (A, f, gamma and
/// cycles all filled in), its time step 0 for "auto".
struct PackingJobConfig {
  PackingJob job;
  VibrationInput vibration_input;
  OutputConfig output;
  PackingJobConfig();
};

/// An explicit-body job: bodies and plane walls, run for `duration`.
struct ExplicitJobConfig {
  SimulationSettings simulation;            ///< materials, gravity, threads; time_step 0 for "auto"
  MassModel mass_model = MassModel::Union;
  std::uint64_t seed = 1;                   ///< (-)
  std::vector<BodyConfig> bodies;           ///< at least one
  std::vector<PlaneWall> walls;             ///< normals of unit length
  RecordConfig record;                      ///< trajectory recording
  std::optional<double> duration;           ///< simulated time (s); required
  double initial_overlap_tolerance = 0.01;  ///< largest overlap allowed at the start, fraction of the smaller element radius (-)
  ExplicitJobConfig() { simulation.time_step = 0; }
};

/// A job: every field has its default, so a job file names only what it changes. Units are SI.
struct JobConfig {
  std::string name = "job";                 ///< used in the default output folder name
  std::variant<PackingJobConfig, ExplicitJobConfig> kind;

  [[nodiscard]] bool isPackingJob() const { return std::holds_alternative<PackingJobConfig>(kind); }
  [[nodiscard]] PackingJobConfig& packing() { return std::get<PackingJobConfig>(kind); }
  [[nodiscard]] const PackingJobConfig& packing() const { return std::get<PackingJobConfig>(kind); }
  [[nodiscard]] ExplicitJobConfig& explicitBodies() { return std::get<ExplicitJobConfig>(kind); }
  [[nodiscard]] const ExplicitJobConfig& explicitBodies() const { return std::get<ExplicitJobConfig>(kind); }
  /// Materials, gravity, time step and threads, of either kind.
  [[nodiscard]] SimulationSettings& simulation();
  [[nodiscard]] const SimulationSettings& simulation() const;

  friend bool operator==(const JobConfig&, const JobConfig&);
};

/// One problem with a job: the path of the field (`bodies[3].velocity`, "" for the file as a whole) and why.
struct ConfigError {
  std::string field;
  std::string message;
  friend bool operator==(const ConfigError&, const ConfigError&) = default;
};

/// The result of reading a job: the config is meaningful only when `errors` is empty.
struct JobParse {
  JobConfig config;
  std::vector<ConfigError> errors;
  bool ok() const { return errors.empty(); }
};

/// Read a job from JSON: unknown fields, wrong types and non-finite numbers are errors, then the values are
/// checked with validateJobConfig. Orientations and normals are normalised; the vibration is completed.
[[nodiscard]] JobParse parseJobConfig(const nlohmann::json& job);

/// As parseJobConfig, from the text of a JSON file; a syntax error is reported with its line and column.
[[nodiscard]] JobParse parseJobConfigText(std::string_view text);

/// As parseJobConfigText, from a file.
[[nodiscard]] JobParse loadJobConfig(const std::filesystem::path& path);

/// Check the values of a typed job (ranges, required fields). Field paths as in the JSON.
[[nodiscard]] std::vector<ConfigError> validateJobConfig(const JobConfig& job);

/// The job with every default written out, and "version"; reading it back gives the same JobConfig.
[[nodiscard]] nlohmann::json toJson(const JobConfig& job);

/// toJson(job) as text for people: indented, with short arrays of numbers (vectors) kept on one line.
[[nodiscard]] std::string toJsonText(const JobConfig& job);

/// Shape of a body in the job's JSON form; equal specs give equal JSON, so it also serves as a cache key.
[[nodiscard]] nlohmann::json toJson(const ShapeSpec& shape);

/// "union" or "solid".
[[nodiscard]] std::string_view massModelName(MassModel model);

/// Version of cubepack, as written to job.json.
[[nodiscard]] std::string_view cubepackVersion();

/// "field: message", or just the message when the field is "".
[[nodiscard]] std::string toString(const ConfigError& error);

}  // namespace cubepack
