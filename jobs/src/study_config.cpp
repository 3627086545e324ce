#include "cubepack/jobs/study_config.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

namespace cubepack {

namespace {

using nlohmann::json;
using nlohmann::ordered_json;

constexpr int kMaxSeeds = 1000;

/// "a.b_c.d": lower-case names joined by dots, as the job's fields are.
bool isFieldPath(const std::string& path) {
  if (path.empty() || path.front() == '.' || path.back() == '.') return false;
  char previous = '.';
  for (const char c : path) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.';
    if (!ok || (c == '.' && previous == '.')) return false;
    previous = c;
  }
  return true;
}


constexpr std::size_t kMaxValuesNameLength = 120;

/// A member's folder name: the values said, characters a file name can hold.
std::string safeName(const std::string& name) {
  std::string out;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '_' || c == '-' || c == '=';
    out += ok ? c : '-';
  }
  return out;
}

/// Set `path` ("a.b.c") of `job` to `value`, making the objects on the way; false when a part of the way is
/// not an object.
bool setField(json& job, const std::string& path, const json& value) {
  json* at = &job;
  std::size_t begin = 0;
  while (true) {
    const auto dot = path.find('.', begin);
    const std::string key = path.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin);
    if (!at->is_object()) return false;
    if (dot == std::string::npos) {
      (*at)[key] = value;
      return true;
    }
    at = &(*at)[key];
    if (at->is_null()) *at = json::object();
    begin = dot + 1;
  }
}

/// True when error field `field` is the axis `path` or lies inside it.
bool concerns(const std::string& field, const std::string& path) {
  if (field.compare(0, path.size(), path) != 0) return false;
  return field.size() == path.size() || field[path.size()] == '.' || field[path.size()] == '[';
}

void readSeeds(const ordered_json& j, StudyConfig& study, std::vector<ConfigError>& errors) {
  if (j.is_number_integer()) {
    const auto n = j.get<long long>();
    if (n < 1 || n > kMaxSeeds) {
      errors.push_back({"seeds", "a count of seeds must lie in [1, " + std::to_string(kMaxSeeds) + "]"});
      return;
    }
    study.seeds.clear();
    for (int s = 1; s <= n; ++s) study.seeds.push_back(s);
    return;
  }
  if (!j.is_array() || j.empty()) {
    errors.push_back({"seeds", "expected a count of seeds or a non-empty list of seeds"});
    return;
  }
  study.seeds.clear();
  std::set<long long> seen;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string field = "seeds[" + std::to_string(i) + "]";
    if (!j[i].is_number_integer() || j[i].get<long long>() < 0 || j[i].get<long long>() > 2147483647) {
      errors.push_back({field, "expected a seed: an integer in [0, 2147483647]"});
    } else if (!seen.insert(j[i].get<long long>()).second) {
      errors.push_back({field, "seed " + std::to_string(j[i].get<long long>()) + " is given twice"});
    } else {
      study.seeds.push_back(static_cast<int>(j[i].get<long long>()));
    }
  }
  if (study.seeds.size() > static_cast<std::size_t>(kMaxSeeds))
    errors.push_back({"seeds", "at most " + std::to_string(kMaxSeeds) + " seeds"});
}

void readAxes(const ordered_json& j, StudyConfig& study, std::vector<ConfigError>& errors) {
  if (!j.is_object() || j.empty()) {
    errors.push_back({"vary", R"(expected an object of one or more job fields and their values, e.g. {"vibration.gamma": [1, 2, 3]})"});
    return;
  }
  for (const auto& [field, values] : j.items()) {
    const std::string at = "vary." + field;
    if (!isFieldPath(field)) {
      errors.push_back({at, "expected a job field path such as vibration.gamma"});
      continue;
    }
    if (field == "seed" || field == "name") {
      errors.push_back({at, field == "seed" ? R"(give the seeds with "seeds")" : "members are named by their values"});
      continue;
    }
    if (!values.is_array() || values.empty()) {
      errors.push_back({at, "expected a non-empty list of values"});
      continue;
    }
    StudyAxis axis;
    axis.field = field;
    for (const auto& value : values) axis.values.push_back(json::parse(value.dump()));
    study.axes.push_back(std::move(axis));
  }
}

}  // namespace

std::string studyValueText(const json& value) {
  if (value.is_number()) {
    char text[40];
    std::snprintf(text, sizeof text, "%.12g", value.get<double>());
    return text;
  }
  if (value.is_string()) return value.get<std::string>();
  return value.dump();
}

std::string axisLabel(const StudyConfig& study, std::size_t axis) {
  auto last = [](const std::string& path) { return path.substr(path.rfind('.') + 1); };
  const std::string mine = last(study.axes[axis].field);
  for (std::size_t k = 0; k < study.axes.size(); ++k)
    if (k != axis && last(study.axes[k].field) == mine) return study.axes[axis].field;
  return mine;
}

StudyParse parseStudy(const ordered_json& j, const StudyLimits& limits) {
  StudyParse out;
  std::vector<ConfigError>& errors = out.errors;
  StudyConfig& study = out.config;
  if (!j.is_object()) {
    errors.push_back({"", "expected a JSON object"});
    return out;
  }
  for (const auto& [key, value] : j.items()) {
    if (key == "name") {
      if (!value.is_string() || value.get<std::string>().empty()) errors.push_back({"name", "expected a non-empty string"});
      else study.name = value.get<std::string>();
    } else if (key == "base") {
      if (!value.is_object()) errors.push_back({"base", "expected a job (an object)"});
      else study.base = json::parse(value.dump());
    } else if (key == "vary") {
      readAxes(value, study, errors);
    } else if (key == "combine") {
      if (value == "product") study.zip = false;
      else if (value == "zip") study.zip = true;
      else errors.push_back({"combine", R"(expected "product" (every combination) or "zip" (the i-th values together))"});
    } else if (key == "seeds") {
      readSeeds(value, study, errors);
    } else if (key != "version") {
      errors.push_back({key, "unknown field"});
    }
  }
  if (!j.contains("vary")) errors.push_back({"vary", "required: the job fields the study varies and their values"});
  if (study.base.contains("bodies"))
    errors.push_back({"base.bodies", "a study varies vibrated-packing jobs; explicit-body jobs run with cubepack run"});
  if (study.base.contains("seed")) errors.push_back({"base.seed", R"(give the seeds with "seeds")"});
  if (study.zip) {
    for (std::size_t k = 1; k < study.axes.size(); ++k)
      if (study.axes[k].values.size() != study.axes[0].values.size())
        errors.push_back({"vary." + study.axes[k].field,
                          "has " + std::to_string(study.axes[k].values.size()) + " values and vary." +
                              study.axes[0].field + " " + std::to_string(study.axes[0].values.size()) +
                              "; zip takes their i-th values together, so they must have as many"});
  }
  // No two points alike: every combination needs each axis's values distinct; zip needs the i-th values of the
  // axes, taken together, distinct (one axis may repeat a value that another axis tells apart).
  if (errors.empty()) {
    const std::size_t tuples = study.zip && !study.axes.empty() ? study.axes[0].values.size() : 0;
    std::set<std::string> seen_tuples;
    for (std::size_t i = 0; i < tuples; ++i) {
      std::string tuple;
      for (const StudyAxis& axis : study.axes) tuple += studyValueText(axis.values[i]) + "\n";
      if (!seen_tuples.insert(tuple).second)
        errors.push_back({"vary." + study.axes[0].field + "[" + std::to_string(i) + "]",
                          "point " + std::to_string(i) + " has the values of an earlier point"});
    }
    for (std::size_t k = 0; !study.zip && k < study.axes.size(); ++k) {
      std::set<std::string> names;
      for (std::size_t i = 0; i < study.axes[k].values.size(); ++i) {
        const std::string text = studyValueText(study.axes[k].values[i]);
        if (!names.insert(text).second)
          errors.push_back({"vary." + study.axes[k].field + "[" + std::to_string(i) + "]", "value " + text + " is given twice"});
      }
    }
  }
  if (!errors.empty()) return out;

  // The points: every combination (the last axis fastest), or the i-th values together.
  std::vector<std::vector<std::size_t>> points;
  if (study.zip) {
    for (std::size_t i = 0; i < study.axes[0].values.size(); ++i) points.emplace_back(study.axes.size(), i);
  } else {
    points.emplace_back();
    for (const StudyAxis& axis : study.axes) {
      std::vector<std::vector<std::size_t>> next;
      for (const auto& point : points)
        for (std::size_t i = 0; i < axis.values.size(); ++i) {
          next.push_back(point);
          next.back().push_back(i);
        }
      points = std::move(next);
    }
  }
  const std::size_t count = points.size() * study.seeds.size();
  if (count > static_cast<std::size_t>(limits.max_members)) {
    errors.push_back({"vary", std::to_string(count) + " members (" + std::to_string(points.size()) + " points x " +
                                  std::to_string(study.seeds.size()) + " seeds) are more than the limit of " +
                                  std::to_string(limits.max_members) + " (--max-study-members)"});
    return out;
  }

  std::set<std::pair<std::string, std::string>> reported;
  auto report = [&](const StudyMember& m, const std::vector<std::size_t>& point, const ConfigError& e) {
    ConfigError mapped{"base." + e.field, e.message};
    if (e.field.empty()) mapped.field = "base";
    for (std::size_t k = 0; k < study.axes.size(); ++k) {
      if (concerns(e.field, study.axes[k].field)) {
        mapped.field = "vary." + study.axes[k].field + "[" + std::to_string(point[k]) + "]";
        mapped.message = e.message + " (" + study.axes[k].field + " = " + studyValueText(m.values[k]) + ")";
      }
    }
    if (reported.insert({mapped.field, mapped.message}).second) errors.push_back(mapped);
  };
  for (std::size_t p = 0; p < points.size(); ++p) {
    for (const int seed : study.seeds) {
      StudyMember m;
      m.index = static_cast<int>(out.members.size());
      m.point = static_cast<int>(p);
      m.seed = seed;
      json job = study.base;
      std::string name;
      bool placed = true;
      for (std::size_t k = 0; k < study.axes.size(); ++k) {
        const json& value = study.axes[k].values[points[p][k]];
        m.values.push_back(value);
        name += axisLabel(study, k) + "=" + studyValueText(value) + "_";
        if (!setField(job, study.axes[k].field, value)) {
          placed = false;
          report(m, points[p], {study.axes[k].field, "lies inside a field of the base job that is not an object"});
        }
      }
      // A folder name holds at most 255 bytes, and the pour's file names add to it: many axes name the member
      // by its point (summary.csv's "point"; members.csv has the values).
      if (name.size() > kMaxValuesNameLength) name = "point=" + std::to_string(p) + "_";
      m.name = safeName(name + "seed=" + std::to_string(seed));
      job["seed"] = seed;
      job["name"] = study.name + "/" + m.name;
      if (!placed) continue;
      JobParse parse = parseJobConfig(job);
      for (const ConfigError& e : parse.errors) report(m, points[p], e);
      if (!parse.ok()) continue;
      for (const ConfigError& e : checkJobLimits(parse.config.packing(), limits.job)) report(m, points[p], e);
      m.job = std::move(parse.config);
      out.members.push_back(std::move(m));
    }
  }
  if (!errors.empty()) out.members.clear();
  return out;
}

StudyParse parseStudyText(std::string_view text, const StudyLimits& limits) {
  ordered_json j;
  try {
    j = ordered_json::parse(text);
  } catch (const ordered_json::exception& e) {
    // As for a job: the syntax error with where it is (parseJobConfigText words it).
    StudyParse out;
    const JobParse job = parseJobConfigText(text);
    out.errors = job.errors.empty() ? std::vector<ConfigError>{{"", e.what()}} : job.errors;
    return out;
  }
  return parseStudy(j, limits);
}

StudyParse loadStudy(const std::filesystem::path& path, const StudyLimits& limits) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    StudyParse out;
    out.errors.push_back({"", "cannot read the study file " + path.string()});
    return out;
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parseStudyText(text.str(), limits);
}

ordered_json toJson(const StudyConfig& study) {
  ordered_json vary = ordered_json::object();
  for (const StudyAxis& axis : study.axes) {
    ordered_json values = ordered_json::array();
    for (const json& v : axis.values) values.push_back(ordered_json::parse(v.dump()));
    vary[axis.field] = values;
  }
  ordered_json j;
  j["version"] = std::string(cubepackVersion());
  j["name"] = study.name;
  j["base"] = ordered_json::parse(study.base.dump());
  j["vary"] = vary;
  j["combine"] = study.zip ? "zip" : "product";
  j["seeds"] = study.seeds;
  return j;
}

}  // namespace cubepack
