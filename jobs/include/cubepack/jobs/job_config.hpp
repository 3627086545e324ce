#pragma once
// A job as its JSON file gives it, read into typed structs with every default filled in, and written back.
//
// Two kinds of job (docs/architecture.md, "A job"): a vibrated-packing job (sections particle, container, pour,
// vibration, relax, output), and an explicit-body job, which lists bodies and walls and runs for a duration,
// recording trajectory.csv. A job that lists bodies is an explicit-body job. Each top-level section has its
// own reader in job_config.cpp, so a new section is one more reader and one more entry in the table.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "cubepack/material.hpp"
#include "cubepack/shape.hpp"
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

/// The pictures of a vibrated-packing job: packing.png and, when asked, one per snapshot.
struct PngOutputConfig {
  enum class ColorBy { Orientation, Cn };
  ColorBy color_by = ColorBy::Orientation;  ///< packing.png coloured by orientation (IPF) or coordination number
  bool cut = false;               ///< leave out the half of the bed nearer the viewer, showing the interior
  bool hide_walls = false;        ///< draw the floor only
  int width = 1280;               ///< (pixels)
  int height = 960;               ///< (pixels)
  bool snapshots = false;         ///< also packing_NNNN.png beside each snapshot packing_NNNN.vtu
};

/// What a vibrated-packing job writes besides its results.
struct OutputConfig {
  long progress_every = 0;        ///< steps between progress records (-); 0: ten per vibration cycle
  double checkpoint_every = 120;  ///< wall time between checkpoints (s); 0: only when stopped
  long probe_samples = 20000;     ///< density sample points of a progress record (-)
  int snapshots_every_cycles = 10;  ///< vibration cycles between snapshots packing_NNNN.vtu (-); 0: only at the
                                    ///< end of the pour and at the end
  PngOutputConfig png;
};

/// The vibrated-packing part of a job (docs/physics.md §4-5).
struct PackingConfig {
  ShapeSpec particle;                  ///< shape; default a cube of 10 mm, 4 spheres per edge, r = a/6
  int count = 500;                     ///< particles (-)
  ContainerSpec container;             ///< default a 0.1 m x 0.1 m box
  PourSettings pour;
  VibrationSettings vibration;         ///< amplitude, frequency and gamma all filled in
  bool amplitude_given = false;        ///< which two of amplitude, frequency, gamma the job gave (the third follows)
  bool frequency_given = true;
  bool gamma_given = true;
  std::optional<double> vibration_duration;  ///< (s); when given, it sets the cycles
  SettleCriterion relax{1e-6, 0.1, 20};
  OutputConfig output;
  PackingConfig() {
    particle.type = ShapeSpec::Type::Cube;
    particle.sides = Vec3::Constant(0.01);
    particle.spheres_per_edge = 4;
    particle.sphere_radius = 0.01 / 6;
  }
};

/// A job: every field has its default, so a job file names only what it changes. Units are SI.
struct JobConfig {
  std::string name = "job";                 ///< used in the default output folder name
  int seed = 1;                             ///< random seed (-)
  Material material;                        ///< particle material
  Material wall_material;                   ///< wall material
  MassModel mass_model = MassModel::Union;  ///< "union" or "solid"
  Vec3 gravity{0, 0, -9.81};                ///< (m/s^2)
  std::optional<double> time_step;          ///< (s); empty: "auto", chosen by the engine from the shapes
  std::optional<double> duration;           ///< simulated time (s); required when bodies are given
  int threads = 0;                          ///< OpenMP threads; 0: all cores
  std::vector<BodyConfig> bodies;           ///< explicit bodies
  std::vector<PlaneWall> walls;             ///< plane walls, normals of unit length
  RecordConfig record;                      ///< trajectory recording
  double initial_overlap_tolerance = 0.01;  ///< largest overlap allowed at the start, fraction of the smaller element radius (-)
  PackingConfig packing;                    ///< the vibrated-packing job, when no bodies are listed
  bool lists_bodies = false;                ///< the job has a "bodies" key: an explicit-body job

  bool isPackingJob() const { return !lists_bodies && bodies.empty(); }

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
/// checked with validateJobConfig. Orientations and normals are normalised.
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

/// The default element sphere radius of a cube or cuboid with n spheres along its longest edge L:
/// min(L/(n + 2), shortest edge/4), which is a/6 for the default cube, n = 4 (m).
[[nodiscard]] double defaultSphereRadius(const ShapeSpec& shape);

/// The engine's form of a vibrated-packing job (time step 0 when "auto").
[[nodiscard]] PackingJob toPackingJob(const JobConfig& job);

/// "union" or "solid".
[[nodiscard]] std::string_view massModelName(MassModel model);

/// Version of cubepack, as written to job.json.
[[nodiscard]] std::string_view cubepackVersion();

/// "field: message", or just the message when the field is "".
[[nodiscard]] std::string toString(const ConfigError& error);

}  // namespace cubepack
