#pragma once
// A study: a base vibrated-packing job, one or more of its fields varied, and seeds (replicates). Its members
// are ordinary jobs, one per combination of values and seed, checked as jobs are, with each error's path
// saying where in the study it comes from (docs/architecture.md, "A study").
//
//   { "name": "gamma", "base": { ...a job... },
//     "vary": { "vibration.gamma": [1, 2, 3] },   // one or more axes: a field of the job and its values
//     "combine": "product",                       // or "zip": the i-th values of every axis together
//     "seeds": 3 }                                // or a list of seeds, e.g. [1, 2, 3]
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "cubepack/jobs/job_config.hpp"
#include "cubepack/jobs/job_submission.hpp"

namespace cubepack {

/// One varied field of the base job and the values it takes.
struct StudyAxis {
  std::string field;                   ///< a job field path, e.g. "vibration.gamma", "container.width"
  std::vector<nlohmann::json> values;  ///< at least one; numbers, strings or booleans as the field takes
};

struct StudyConfig {
  std::string name = "study";
  nlohmann::json base = nlohmann::json::object();  ///< the base job as given (defaults are filled per member)
  std::vector<StudyAxis> axes;                     ///< in the order the study gives them
  bool zip = false;                                ///< false: every combination; true: the i-th values together
  std::vector<int> seeds{1};                       ///< replicates of every point
};

/// One job of a study: a point (one value per axis) and a seed.
struct StudyMember {
  int index = 0;                       ///< in the study's order: points in order, seeds fastest
  int point = 0;                       ///< index of its point (-)
  std::vector<nlohmann::json> values;  ///< one per axis
  int seed = 1;
  std::string name;                    ///< its folder's name, saying its values, e.g. "gamma=2_seed=1"
  JobConfig job;                       ///< the filled job; its name is "<study>/<member name>"
};

/// The limits a study keeps, beyond those of each of its jobs.
struct StudyLimits {
  int max_members = 500;               ///< jobs in one study (-)
  SubmissionLimits job;                ///< each member's particles and simulated time
};

struct StudyParse {
  StudyConfig config;
  std::vector<StudyMember> members;
  std::vector<ConfigError> errors;
  bool ok() const { return errors.empty(); }
};

/// Read a study, expand it into its members and check each of them (and the limits).
[[nodiscard]] StudyParse parseStudy(const nlohmann::ordered_json& study, const StudyLimits& limits = {});
/// As parseStudy from the text of a JSON file (the axes keep the order the text gives them).
[[nodiscard]] StudyParse parseStudyText(std::string_view text, const StudyLimits& limits = {});
[[nodiscard]] StudyParse loadStudy(const std::filesystem::path& path, const StudyLimits& limits = {});

/// The study with its defaults filled in (combine, the seed list), as study.json holds it.
[[nodiscard]] nlohmann::ordered_json toJson(const StudyConfig& study);

/// A varied value as member names, tables and pictures write it: a number with up to 12 significant digits
/// ("0.06", "2.5"), a string as it is, anything else as JSON.
[[nodiscard]] std::string studyValueText(const nlohmann::json& value);

/// "gamma" for "vibration.gamma": the short name of an axis in member names, plots and tables (the whole
/// path when two axes of the study share their last part).
[[nodiscard]] std::string axisLabel(const StudyConfig& study, std::size_t axis);

}  // namespace cubepack
