#include "cubepack/jobs/job_config.hpp"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <utility>

namespace cubepack {
namespace {

using nlohmann::json;

std::string at(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string at(const std::string& path, std::size_t index) { return path + "[" + std::to_string(index) + "]"; }

/// Reads JSON values into typed ones, collecting an error with the field's path for each that does not fit.
/// Each getter returns nothing when the value is absent or wrong (then it has reported why).
class Reader {
 public:
  explicit Reader(std::vector<ConfigError>& errors) : errors_(errors) {}

  void fail(std::string field, std::string message) {
    unread_.push_back(field);
    errors_.push_back({std::move(field), std::move(message)});
  }

  /// Mark a part of the job as not read (its error reported under another path), so its values go unchecked.
  void skip(std::string path) { unread_.push_back(std::move(path)); }

  /// Paths whose values could not be read.
  const std::vector<std::string>& unread() const { return unread_; }

  /// True when `j` is an object; each key not in `known` is reported as unknown.
  bool object(const json& j, const std::string& path, std::initializer_list<std::string_view> known) {
    if (!j.is_object()) {
      fail(path, "expected an object");
      return false;
    }
    for (const auto& item : j.items()) {
      if (std::find(known.begin(), known.end(), item.key()) == known.end()) fail(at(path, item.key()), "unknown field");
    }
    return true;
  }

  std::optional<double> number(const json& j, const std::string& path) {
    if (!j.is_number()) {
      fail(path, "expected a number");
      return std::nullopt;
    }
    const double v = j.get<double>();
    if (!std::isfinite(v)) {
      fail(path, "expected a finite number");
      return std::nullopt;
    }
    return v;
  }

  std::optional<int> integer(const json& j, const std::string& path) {
    if (j.is_number_integer()) {
      // Signed and unsigned integers both land here; keep those that fit an int.
      if (j.is_number_unsigned() ? j.get<std::uint64_t>() <= std::uint64_t(std::numeric_limits<int>::max())
                                 : (j.get<std::int64_t>() >= std::numeric_limits<int>::min() &&
                                    j.get<std::int64_t>() <= std::numeric_limits<int>::max())) {
        return static_cast<int>(j.get<std::int64_t>());
      }
    } else if (j.is_number_float()) {
      // 1e3 is a float in JSON; accept it when it is a whole number.
      const double v = j.get<double>();
      if (std::isfinite(v) && v == std::floor(v) && std::abs(v) <= double(std::numeric_limits<int>::max())) {
        return static_cast<int>(v);
      }
    }
    fail(path, "expected an integer");
    return std::nullopt;
  }

  std::optional<std::string> string(const json& j, const std::string& path) {
    if (!j.is_string()) {
      fail(path, "expected a string");
      return std::nullopt;
    }
    return j.get<std::string>();
  }

  /// Exactly `n` finite numbers; `what` names them in the message ("3 finite numbers").
  std::optional<std::vector<double>> numbers(const json& j, const std::string& path, std::size_t n,
                                             const std::string& what) {
    std::vector<double> out;
    if (j.is_array() && j.size() == n) {
      for (const auto& e : j) {
        if (!e.is_number() || !std::isfinite(e.get<double>())) break;
        out.push_back(e.get<double>());
      }
    }
    if (out.size() != n) {
      fail(path, "expected " + what);
      return std::nullopt;
    }
    return out;
  }

  std::optional<Vec3> vec3(const json& j, const std::string& path) {
    auto v = numbers(j, path, 3, "3 finite numbers");
    if (!v) return std::nullopt;
    return Vec3((*v)[0], (*v)[1], (*v)[2]);
  }

  /// A direction, normalised; the zero vector is an error.
  std::optional<Vec3> direction(const json& j, const std::string& path) {
    auto v = vec3(j, path);
    if (!v) return std::nullopt;
    const double n = v->norm();
    if (n == 0) {
      fail(path, "zero vector cannot be normalised");
      return std::nullopt;
    }
    // Leave an already unit vector untouched, so that writing and reading a job changes no bit.
    if (std::abs(n - 1) > 4 * std::numeric_limits<double>::epsilon()) *v /= n;
    return v;
  }

  /// A rotation [w, x, y, z], normalised; the zero quaternion is an error.
  std::optional<Quat> rotation(const json& j, const std::string& path) {
    auto v = numbers(j, path, 4, "4 finite numbers [w, x, y, z]");
    if (!v) return std::nullopt;
    Quat q((*v)[0], (*v)[1], (*v)[2], (*v)[3]);
    const double n = q.norm();
    if (n == 0) {
      fail(path, "zero quaternion cannot be normalised");
      return std::nullopt;
    }
    if (std::abs(n - 1) > 4 * std::numeric_limits<double>::epsilon()) q.coeffs() /= n;
    return q;
  }

  // The same getters for an optional member `key` of `object` at `path`: nothing when it is absent.
  template <class Getter>
  auto member(const json& object, std::string_view key, const std::string& path, Getter get)
      -> decltype((this->*get)(object, path)) {
    const auto it = object.find(key);
    if (it == object.end()) return std::nullopt;
    return (this->*get)(*it, at(path, key));
  }

 private:
  std::vector<ConfigError>& errors_;
  std::vector<std::string> unread_;
};

// ---- sections: one reader per part of a job ----

void readMaterial(Reader& r, const json& j, const std::string& path, Material& m) {
  if (!r.object(j, path,
                {"density", "youngs_modulus", "poisson_ratio", "sliding_friction", "rolling_friction", "restitution",
                 "damping_normal", "damping_tangential", "damping_scope"})) {
    return;
  }
  if (auto v = r.member(j, "density", path, &Reader::number)) m.density = *v;
  if (auto v = r.member(j, "youngs_modulus", path, &Reader::number)) m.youngs_modulus = *v;
  if (auto v = r.member(j, "poisson_ratio", path, &Reader::number)) m.poisson_ratio = *v;
  if (auto v = r.member(j, "sliding_friction", path, &Reader::number)) m.sliding_friction = *v;
  if (auto v = r.member(j, "rolling_friction", path, &Reader::number)) m.rolling_friction = *v;
  if (auto v = r.member(j, "damping_normal", path, &Reader::number)) m.damping_normal = *v;
  if (auto v = r.member(j, "damping_tangential", path, &Reader::number)) m.damping_tangential = *v;
  if (auto name = r.member(j, "damping_scope", path, &Reader::string)) {
    if (*name == "element") m.damping_scope = DampingScope::Element;
    else if (*name == "pair") m.damping_scope = DampingScope::Pair;
    else r.fail(at(path, "damping_scope"), R"(expected "element" or "pair")");
  }
  if (j.contains("restitution") && j.contains("damping_normal")) {
    r.fail(at(path, "restitution"), "cannot be given together with damping_normal");
  } else if (auto v = r.member(j, "restitution", path, &Reader::number)) {
    m.restitution = *v;
  }
}

ShapeSpec::Type readShapeType(Reader& r, const json& j, const std::string& path, bool& ok) {
  ok = false;
  const auto it = j.find("type");
  if (it == j.end()) {
    r.fail(at(path, "type"), "required");
    return ShapeSpec::Type::Cube;
  }
  const auto name = r.string(*it, at(path, "type"));
  if (!name) return ShapeSpec::Type::Cube;
  ok = true;
  if (*name == "sphere") return ShapeSpec::Type::Sphere;
  if (*name == "cube") return ShapeSpec::Type::Cube;
  if (*name == "cuboid") return ShapeSpec::Type::Cuboid;
  if (*name == "spheres") return ShapeSpec::Type::Spheres;
  ok = false;
  r.fail(at(path, "type"), R"(expected one of "sphere", "cube", "cuboid", "spheres")");
  return ShapeSpec::Type::Cube;
}

void readShape(Reader& r, const json& j, const std::string& path, ShapeSpec& s) {
  if (!j.is_object()) {
    r.fail(path, "expected an object");
    return;
  }
  bool ok = false;
  s.type = readShapeType(r, j, path, ok);
  if (!ok) {
    // Without a type the other keys cannot be judged.
    r.skip(path);
    return;
  }
  switch (s.type) {
    case ShapeSpec::Type::Sphere:
      r.object(j, path, {"type", "radius"});
      if (auto v = r.member(j, "radius", path, &Reader::number)) s.radius = *v;
      else if (!j.contains("radius")) r.fail(at(path, "radius"), "required");
      return;
    case ShapeSpec::Type::Cube:
      r.object(j, path, {"type", "side", "spheres_per_edge", "sphere_radius"});
      if (auto v = r.member(j, "side", path, &Reader::number)) s.sides = Vec3::Constant(*v);
      else if (!j.contains("side")) r.fail(at(path, "side"), "required");
      break;
    case ShapeSpec::Type::Cuboid:
      r.object(j, path, {"type", "sides", "spheres_per_edge", "sphere_radius"});
      if (auto v = r.member(j, "sides", path, &Reader::vec3)) s.sides = *v;
      else if (!j.contains("sides")) r.fail(at(path, "sides"), "required");
      break;
    case ShapeSpec::Type::Spheres: {
      r.object(j, path, {"type", "spheres"});
      const auto it = j.find("spheres");
      if (it == j.end()) {
        r.fail(at(path, "spheres"), "required");
      } else if (!it->is_array()) {
        r.fail(at(path, "spheres"), "expected an array of [x, y, z, r]");
      } else {
        for (std::size_t i = 0; i < it->size(); ++i) {
          const auto p = at(at(path, "spheres"), i);
          if (auto v = r.numbers((*it)[i], p, 4, "4 finite numbers [x, y, z, r]")) {
            s.centres.emplace_back((*v)[0], (*v)[1], (*v)[2]);
            s.radii.push_back((*v)[3]);
          }
        }
      }
      return;
    }
  }
  // Cube and cuboid.
  if (auto v = r.member(j, "spheres_per_edge", path, &Reader::integer)) s.spheres_per_edge = *v;
  if (auto v = r.member(j, "sphere_radius", path, &Reader::number)) s.sphere_radius = *v;
  else if (!j.contains("sphere_radius")) s.sphere_radius = defaultSphereRadius(s);
}

void readBody(Reader& r, const json& j, const std::string& path, BodyConfig& b) {
  if (!r.object(j, path, {"shape", "position", "orientation", "velocity", "angular_velocity"})) return;
  if (j.contains("shape")) readShape(r, j["shape"], at(path, "shape"), b.shape);
  else r.fail(at(path, "shape"), "required");
  if (auto v = r.member(j, "position", path, &Reader::vec3)) b.position = *v;
  else if (!j.contains("position")) r.fail(at(path, "position"), "required");
  if (auto v = r.member(j, "orientation", path, &Reader::rotation)) b.orientation = *v;
  if (auto v = r.member(j, "velocity", path, &Reader::vec3)) b.velocity = *v;
  if (auto v = r.member(j, "angular_velocity", path, &Reader::vec3)) b.angular_velocity = *v;
}

void readMotion(Reader& r, const json& j, const std::string& path, SinusoidalMotion& m) {
  if (!r.object(j, path, {"axis", "amplitude", "frequency", "phase"})) return;
  if (auto v = r.member(j, "axis", path, &Reader::direction)) m.axis = *v;
  if (auto v = r.member(j, "amplitude", path, &Reader::number)) m.amplitude = *v;
  if (auto v = r.member(j, "frequency", path, &Reader::number)) m.frequency = *v;
  if (auto v = r.member(j, "phase", path, &Reader::number)) m.phase = *v;
}

void readWall(Reader& r, const json& j, const std::string& path, PlaneWall& w) {
  if (!r.object(j, path, {"type", "point", "normal", "motion"})) return;
  if (auto type = r.member(j, "type", path, &Reader::string); type && *type != "plane") {
    r.fail(at(path, "type"), R"(expected "plane")");
  }
  if (auto v = r.member(j, "point", path, &Reader::vec3)) w.point = *v;
  if (auto v = r.member(j, "normal", path, &Reader::direction)) w.normal = *v;
  if (j.contains("motion")) readMotion(r, j["motion"], at(path, "motion"), w.motion);
}

/// A list of items, each read by `read`; a failed item still takes its place so indices stay those of the file.
template <class Item, class ReadItem>
void readList(Reader& r, const json& j, const std::string& path, std::vector<Item>& out, ReadItem read) {
  if (!j.is_array()) {
    r.fail(path, "expected an array");
    return;
  }
  out.clear();
  for (std::size_t i = 0; i < j.size(); ++i) read(r, j[i], at(path, i), out.emplace_back());
}

void readRecord(Reader& r, const json& j, const std::string& path, RecordConfig& rec) {
  if (!r.object(j, path, {"every_steps"})) return;
  if (auto v = r.member(j, "every_steps", path, &Reader::integer)) rec.every_steps = *v;
}

// ---- vibrated-packing sections ----

void readParticle(Reader& r, const json& j, const std::string& path, PackingJob& c) {
  if (!r.object(j, path, {"shape", "side", "sides", "radius", "spheres_per_edge", "sphere_radius", "count"})) return;
  ShapeSpec& s = c.particle;
  if (auto v = r.member(j, "count", path, &Reader::integer)) c.count = *v;
  if (auto name = r.member(j, "shape", path, &Reader::string)) {
    if (*name == "cube") s.type = ShapeSpec::Type::Cube;
    else if (*name == "cuboid") s.type = ShapeSpec::Type::Cuboid;
    else if (*name == "sphere") s.type = ShapeSpec::Type::Sphere;
    else r.fail(at(path, "shape"), R"(expected one of "cube", "cuboid", "sphere")");
  }
  const bool box = s.type == ShapeSpec::Type::Cube || s.type == ShapeSpec::Type::Cuboid;
  auto notFor = [&](std::string_view key, const char* why) {
    if (j.contains(key)) r.fail(at(path, key), why);
  };
  if (s.type == ShapeSpec::Type::Cube) {
    notFor("sides", R"(for "cuboid"; a cube has "side")");
    if (auto v = r.member(j, "side", path, &Reader::number)) s.sides = Vec3::Constant(*v);
  } else if (s.type == ShapeSpec::Type::Cuboid) {
    notFor("side", R"(for "cube"; a cuboid has "sides")");
    if (auto v = r.member(j, "sides", path, &Reader::vec3)) s.sides = *v;
  }
  if (s.type == ShapeSpec::Type::Sphere) {
    notFor("side", R"(for "cube")");
    notFor("sides", R"(for "cuboid")");
    notFor("spheres_per_edge", "for cubes and cuboids");
    notFor("sphere_radius", "for cubes and cuboids");
    if (auto v = r.member(j, "radius", path, &Reader::number)) s.radius = *v;
    else if (!j.contains("radius")) s.radius = 0.005;
  } else {
    notFor("radius", R"(for "sphere")");
  }
  if (box) {
    if (auto v = r.member(j, "spheres_per_edge", path, &Reader::integer)) s.spheres_per_edge = *v;
    if (auto v = r.member(j, "sphere_radius", path, &Reader::number)) s.sphere_radius = *v;
    else if (!j.contains("sphere_radius")) s.sphere_radius = defaultSphereRadius(s);
  }
}

void readContainer(Reader& r, const json& j, const std::string& path, ContainerSpec& c) {
  if (!r.object(j, path, {"type", "width", "depth", "diameter", "periodic_xy", "floor_z"})) return;
  if (auto name = r.member(j, "type", path, &Reader::string)) {
    if (*name == "box") c.type = ContainerSpec::Type::Box;
    else if (*name == "cylinder") c.type = ContainerSpec::Type::Cylinder;
    else if (*name == "periodic") c.type = ContainerSpec::Type::Periodic;
    else r.fail(at(path, "type"), R"(expected one of "box", "cylinder", "periodic")");
  }
  if (const auto it = j.find("periodic_xy"); it != j.end()) {
    if (!it->is_boolean()) r.fail(at(path, "periodic_xy"), "expected true or false");
    else if (it->get<bool>() && c.type == ContainerSpec::Type::Cylinder)
      r.fail(at(path, "periodic_xy"), "a cylinder cannot be periodic");
    else if (it->get<bool>()) c.type = ContainerSpec::Type::Periodic;
    else if (c.type == ContainerSpec::Type::Periodic) r.fail(at(path, "periodic_xy"), R"(contradicts "type": "periodic")");
  }
  if (auto v = r.member(j, "width", path, &Reader::number)) c.width = *v;
  if (auto v = r.member(j, "depth", path, &Reader::number)) c.depth = *v;
  if (auto v = r.member(j, "diameter", path, &Reader::number)) c.diameter = *v;
  if (auto v = r.member(j, "floor_z", path, &Reader::number)) c.floor_z = *v;
}

void readSettle(Reader& r, const json& j, const std::string& path, SettleCriterion& c) {
  if (auto v = r.member(j, "settle_energy", path, &Reader::number)) c.energy = *v;
  if (auto v = r.member(j, "min_time", path, &Reader::number)) c.min_time = *v;
  if (auto v = r.member(j, "max_time", path, &Reader::number)) c.max_time = *v;
}

void readPour(Reader& r, const json& j, const std::string& path, PourSettings& p) {
  if (!r.object(j, path, {"method", "fill_fraction", "floor_gap", "drop_speed", "drop_height", "batch_height",
                          "batch_energy", "batch_max_time", "settle_energy", "min_time", "max_time"}))
    return;
  if (auto name = r.member(j, "method", path, &Reader::string)) {
    if (*name == "column") p.method = PourMethod::Column;
    else if (*name == "batches") p.method = PourMethod::Batches;
    else r.fail(at(path, "method"), R"(expected "column" or "batches")");
  }
  if (auto v = r.member(j, "fill_fraction", path, &Reader::number)) p.fill_fraction = *v;
  if (auto v = r.member(j, "floor_gap", path, &Reader::number)) p.floor_gap = *v;
  if (auto v = r.member(j, "drop_speed", path, &Reader::number)) p.drop_speed = *v;
  if (auto v = r.member(j, "drop_height", path, &Reader::number)) p.drop_height = *v;
  if (auto v = r.member(j, "batch_height", path, &Reader::number)) p.batch_height = *v;
  if (auto v = r.member(j, "batch_energy", path, &Reader::number)) p.batch_energy = *v;
  if (auto v = r.member(j, "batch_max_time", path, &Reader::number)) p.batch_max_time = *v;
  readSettle(r, j, path, p.settle);
}

void readRelax(Reader& r, const json& j, const std::string& path, SettleCriterion& c) {
  if (!r.object(j, path, {"settle_energy", "min_time", "max_time"})) return;
  readSettle(r, j, path, c);
}

void readVibration(Reader& r, const json& j, const std::string& path, PackingJobConfig& c) {
  if (!r.object(j, path, {"axis", "frequency", "amplitude", "gamma", "cycles", "duration", "phases"})) return;
  VibrationSettings& v = c.job.vibration;
  if (auto name = r.member(j, "axis", path, &Reader::string)) {
    if (*name == "x") v.axis = VibrationAxis::X;
    else if (*name == "y") v.axis = VibrationAxis::Y;
    else if (*name == "z") v.axis = VibrationAxis::Z;
    else if (*name == "xyz") v.axis = VibrationAxis::XYZ;
    else r.fail(at(path, "axis"), R"(expected one of "x", "y", "z", "xyz")");
  }
  const bool a = j.contains("amplitude"), f = j.contains("frequency"), g = j.contains("gamma");
  if (a && f && g) {
    r.fail(path, "give two of amplitude, frequency and gamma, not all three");
    return;
  }
  if (auto x = r.member(j, "amplitude", path, &Reader::number)) v.amplitude = *x;
  if (auto x = r.member(j, "frequency", path, &Reader::number)) v.frequency = *x;
  if (auto x = r.member(j, "gamma", path, &Reader::number)) v.gamma = *x;
  // Two of the three: those the job gives, completed by the defaults f = 50 Hz, then gamma = 2.
  c.vibration_input.given = a && (f || !g) ? VibrationGiven::AmplitudeFrequency
                            : a            ? VibrationGiven::AmplitudeGamma
                                           : VibrationGiven::FrequencyGamma;
  if (j.contains("cycles") && j.contains("duration")) r.fail(at(path, "duration"), "give cycles or duration, not both");
  if (auto x = r.member(j, "cycles", path, &Reader::number)) v.cycles = *x;
  if (auto x = r.member(j, "duration", path, &Reader::number)) c.vibration_input.duration = *x;
  if (auto x = r.member(j, "phases", path, &Reader::vec3)) v.phases = {x->x(), x->y(), x->z()};
}

void readPngOutput(Reader& r, const json& j, const std::string& path, PictureOutput& png) {
  if (!r.object(j, path, {"color_by", "cut", "hide_walls", "width", "height", "snapshots"})) return;
  render::PackingImageSettings& image = png.image;
  if (auto v = r.member(j, "color_by", path, &Reader::string)) {
    if (const auto coloring = render::imageColoringFromName(*v)) image.color_by = *coloring;
    else r.fail(at(path, "color_by"), R"(expected "orientation" or "cn")");
  }
  for (auto [key, flag] : {std::pair<const char*, bool*>{"cut", &image.cut}, {"hide_walls", &image.hide_walls},
                           {"snapshots", &png.snapshots}}) {
    if (const auto it = j.find(key); it != j.end()) {
      if (it->is_boolean()) *flag = it->get<bool>();
      else r.fail(at(path, key), "expected true or false");
    }
  }
  if (auto v = r.member(j, "width", path, &Reader::integer)) image.width = *v;
  if (auto v = r.member(j, "height", path, &Reader::integer)) image.height = *v;
}

void readOutput(Reader& r, const json& j, const std::string& path, PackingJobConfig& c) {
  if (!r.object(j, path, {"progress_every", "checkpoint_every", "probe_samples", "snapshots_every_cycles", "png"}))
    return;
  OutputConfig& o = c.output;
  if (auto v = r.member(j, "progress_every", path, &Reader::integer)) c.job.progress_every = *v;
  if (auto v = r.member(j, "checkpoint_every", path, &Reader::number)) o.checkpoint_every = *v;
  if (auto v = r.member(j, "probe_samples", path, &Reader::integer)) c.job.probe_samples = *v;
  if (auto v = r.member(j, "snapshots_every_cycles", path, &Reader::integer)) o.snapshots_every_cycles = *v;
  if (const auto it = j.find("png"); it != j.end()) readPngOutput(r, *it, at(path, "png"), o.png);
}

MassModel& massModelOf(JobConfig& c) {
  return c.isPackingJob() ? c.packing().job.mass_model : c.explicitBodies().mass_model;
}

std::uint64_t& seedOf(JobConfig& c) { return c.isPackingJob() ? c.packing().job.seed : c.explicitBodies().seed; }

/// One top-level key of a job and its reader.
struct Section {
  std::string_view key;
  void (*read)(Reader&, const json&, const std::string& path, JobConfig&);
};

/// A section of one kind of job only: read into that kind, or reported as belonging to the other kind.
template <class Kind, void (*Read)(Reader&, const json&, const std::string&, Kind&)>
void readFor(Reader& r, const json& j, const std::string& path, JobConfig& c) {
  if (Kind* kind = std::get_if<Kind>(&c.kind)) Read(r, j, path, *kind);
  else if constexpr (std::is_same_v<Kind, PackingJobConfig>) r.fail(path, R"(for vibrated-packing jobs; this job lists "bodies")");
  else if (path == "walls") r.fail(path, R"(walls go with bodies; a vibrated-packing job's walls come from "container")");
  else if (path == "duration") r.fail(path, R"(for explicit-body jobs; a vibrated-packing job runs its phases (vibration.cycles))");
  else r.fail(path, R"(for explicit-body jobs, which list "bodies")");
}

constexpr Section kSections[] = {
    {"version", [](Reader& r, const json& j, const std::string& p, JobConfig&) { (void)r.string(j, p); }},
    {"name", [](Reader& r, const json& j, const std::string& p, JobConfig& c) {
       if (auto v = r.string(j, p)) c.name = *v;
     }},
    {"seed", [](Reader& r, const json& j, const std::string& p, JobConfig& c) {
       const auto v = r.integer(j, p);
       if (v && *v < 0) r.fail(p, "must be >= 0");
       else if (v) seedOf(c) = static_cast<std::uint64_t>(*v);
     }},
    {"material",
     [](Reader& r, const json& j, const std::string& p, JobConfig& c) { readMaterial(r, j, p, c.simulation().material); }},
    {"wall_material", [](Reader& r, const json& j, const std::string& p, JobConfig& c) {
       readMaterial(r, j, p, c.simulation().wall_material);
     }},
    {"mass_model", [](Reader& r, const json& j, const std::string& p, JobConfig& c) {
       const auto v = r.string(j, p);
       if (!v) return;
       if (*v == "union") massModelOf(c) = MassModel::Union;
       else if (*v == "solid") massModelOf(c) = MassModel::Solid;
       else r.fail(p, R"(expected "union" or "solid")");
     }},
    {"gravity", [](Reader& r, const json& j, const std::string& p, JobConfig& c) {
       if (auto v = r.vec3(j, p)) c.simulation().gravity = *v;
     }},
    {"time_step", [](Reader& r, const json& j, const std::string& p, JobConfig& c) {
       // 0 stands for "auto" in the typed job, so a time step given as 0 is refused here.
       if (j.is_string() && j.get<std::string>() == "auto") c.simulation().time_step = 0;
       else if (!j.is_number()) r.fail(p, R"(expected "auto" or a number of seconds)");
       else if (const auto v = r.number(j, p); v && !(*v > 0)) r.fail(p, R"(must be > 0 or "auto")");
       else if (v) c.simulation().time_step = *v;
     }},
    {"threads", [](Reader& r, const json& j, const std::string& p, JobConfig& c) {
       if (auto v = r.integer(j, p)) c.simulation().threads = *v;
     }},
    {"duration", readFor<ExplicitJobConfig, [](Reader& r, const json& j, const std::string& p, ExplicitJobConfig& c) {
       if (auto v = r.number(j, p)) c.duration = *v;
     }>},
    {"bodies", readFor<ExplicitJobConfig, [](Reader& r, const json& j, const std::string& p, ExplicitJobConfig& c) {
       readList(r, j, p, c.bodies, readBody);
     }>},
    {"walls", readFor<ExplicitJobConfig, [](Reader& r, const json& j, const std::string& p, ExplicitJobConfig& c) {
       readList(r, j, p, c.walls, readWall);
     }>},
    {"record", readFor<ExplicitJobConfig, [](Reader& r, const json& j, const std::string& p, ExplicitJobConfig& c) {
       readRecord(r, j, p, c.record);
     }>},
    {"initial_overlap_tolerance",
     readFor<ExplicitJobConfig, [](Reader& r, const json& j, const std::string& p, ExplicitJobConfig& c) {
       if (auto v = r.number(j, p)) c.initial_overlap_tolerance = *v;
     }>},
    {"particle", readFor<PackingJobConfig, [](Reader& r, const json& j, const std::string& p, PackingJobConfig& c) {
       readParticle(r, j, p, c.job);
     }>},
    {"container", readFor<PackingJobConfig, [](Reader& r, const json& j, const std::string& p, PackingJobConfig& c) {
       readContainer(r, j, p, c.job.container);
     }>},
    {"pour", readFor<PackingJobConfig, [](Reader& r, const json& j, const std::string& p, PackingJobConfig& c) {
       readPour(r, j, p, c.job.pour);
     }>},
    {"vibration", readFor<PackingJobConfig, readVibration>},
    {"relax", readFor<PackingJobConfig, [](Reader& r, const json& j, const std::string& p, PackingJobConfig& c) {
       readRelax(r, j, p, c.job.relax);
     }>},
    {"output", readFor<PackingJobConfig, readOutput>},
};

/// True when `inner` is `outer` or lies inside it (`bodies[0].shape` is inside `bodies[0]` and `bodies`).
bool within(const std::string& inner, const std::string& outer) {
  if (outer.empty()) return true;
  if (inner.compare(0, outer.size(), outer) != 0) return false;
  return inner.size() == outer.size() || inner[outer.size()] == '.' || inner[outer.size()] == '[';
}

// ---- validation of values ----

class Checker {
 public:
  explicit Checker(std::vector<ConfigError>& errors) : errors_(errors) {}
  void require(bool ok, std::string field, std::string message) {
    if (!ok) errors_.push_back({std::move(field), std::move(message)});
  }

 private:
  std::vector<ConfigError>& errors_;
};

void checkMaterial(Checker& c, const Material& m, const std::string& path) {
  c.require(m.density > 0, at(path, "density"), "must be > 0");
  c.require(m.youngs_modulus > 0, at(path, "youngs_modulus"), "must be > 0");
  c.require(m.poisson_ratio > -1 && m.poisson_ratio < 0.5, at(path, "poisson_ratio"), "must lie in (-1, 0.5)");
  c.require(m.sliding_friction >= 0, at(path, "sliding_friction"), "must be >= 0");
  c.require(m.rolling_friction >= 0, at(path, "rolling_friction"), "must be >= 0");
  c.require(m.damping_normal >= 0, at(path, "damping_normal"), "must be >= 0");
  c.require(m.damping_tangential >= 0, at(path, "damping_tangential"), "must be >= 0");
  if (m.restitution) {
    c.require(*m.restitution > 0 && *m.restitution <= 1, at(path, "restitution"), "must lie in (0, 1]");
  }
}

void checkShape(Checker& c, const ShapeSpec& s, const std::string& path) {
  switch (s.type) {
    case ShapeSpec::Type::Sphere:
      c.require(s.radius > 0, at(path, "radius"), "must be > 0");
      return;
    case ShapeSpec::Type::Spheres:
      c.require(!s.centres.empty(), at(path, "spheres"), "at least one sphere is required");
      c.require(s.centres.size() == s.radii.size(), at(path, "spheres"), "as many radii as centres are required");
      for (std::size_t i = 0; i < s.radii.size(); ++i) {
        c.require(s.radii[i] > 0, at(at(path, "spheres"), i), "radius must be > 0");
      }
      return;
    case ShapeSpec::Type::Cube:
    case ShapeSpec::Type::Cuboid: {
      const bool cube = s.type == ShapeSpec::Type::Cube;
      const double a = s.sides.minCoeff();
      c.require(a > 0, at(path, cube ? "side" : "sides"), cube ? "must be > 0" : "every side must be > 0");
      c.require(s.spheres_per_edge >= 2 && s.spheres_per_edge <= 20, at(path, "spheres_per_edge"),
                "must lie in [2, 20]");
      if (a > 0) {
        c.require(s.sphere_radius > 0 && s.sphere_radius <= a / 2, at(path, "sphere_radius"),
                  cube ? "must satisfy 0 < r <= side/2" : "must satisfy 0 < r <= (shortest side)/2");
      }
      return;
    }
  }
}

void checkSettle(Checker& c, const SettleCriterion& s, const std::string& path) {
  c.require(s.energy > 0, at(path, "settle_energy"), "must be > 0");
  c.require(s.min_time >= 0, at(path, "min_time"), "must be >= 0");
  c.require(s.max_time > 0 && s.max_time >= s.min_time, at(path, "max_time"), "must be > 0 and >= min_time");
}

double particleSize(const ShapeSpec& particle) {
  return particle.type == ShapeSpec::Type::Sphere ? 2 * particle.radius : particle.sides.maxCoeff();
}

void checkVibration(Checker& c, const PackingJobConfig& p, const Vec3& gravity) {
  const VibrationSettings& v = p.job.vibration;
  const VibrationGiven given = p.vibration_input.given;
  const bool amplitude_given = given != VibrationGiven::FrequencyGamma;
  const bool frequency_given = given != VibrationGiven::AmplitudeGamma;
  const bool gamma_given = given != VibrationGiven::AmplitudeFrequency;
  if (amplitude_given) c.require(v.amplitude > 0, "vibration.amplitude", "must be > 0");
  if (frequency_given) c.require(v.frequency > 0, "vibration.frequency", "must be > 0");
  if (gamma_given) c.require(v.gamma > 0, "vibration.gamma", "must be > 0");
  if (p.vibration_input.duration) c.require(*p.vibration_input.duration > 0, "vibration.duration", "must be > 0");
  else c.require(v.cycles > 0, "vibration.cycles", "must be > 0");
  const bool positive = (!amplitude_given || v.amplitude > 0) && (!frequency_given || v.frequency > 0) &&
                        (!gamma_given || v.gamma > 0);
  if (positive && gravity.norm() > 0) {
    // The third of A, f, gamma follows from the two given; a stroke of many particle sizes throws the bed
    // out of any container, and is always a slip of units (mm for m, or a frequency far too low).
    VibrationSettings resolved = v;
    resolveVibration(resolved, gravity.norm(), given);
    const double a = particleSize(p.job.particle);
    const std::string blame = amplitude_given ? "vibration.amplitude" : "vibration.frequency";
    char what[160];
    std::snprintf(what, sizeof what, "amplitude %.3g m is more than 10 particle sizes (%.3g m)", resolved.amplitude, a);
    c.require(resolved.amplitude <= 10 * a, blame, what);
  }
}

void checkPacking(Checker& c, const PackingJobConfig& packing, const Vec3& gravity) {
  const PackingJob& p = packing.job;
  checkShape(c, p.particle, "particle");
  c.require(p.count >= 1 && p.count <= 200000, "particle.count", "must lie in [1, 200000]");
  c.require(p.mass_model != MassModel::Solid || p.particle.type != ShapeSpec::Type::Spheres, "mass_model",
            R"(a list of spheres has no solid form)");
  const double a = particleSize(p.particle);
  const ContainerSpec& box = p.container;
  if (box.type == ContainerSpec::Type::Cylinder) {
    c.require(box.diameter > 2 * a, "container.diameter", "must be more than twice the particle size");
  } else {
    // A periodic cell must hold at least three particle sizes, so a body never meets its own image.
    const double least = box.type == ContainerSpec::Type::Periodic ? 3 * a : 2 * a;
    const char* why = box.type == ContainerSpec::Type::Periodic ? "must be at least three particle sizes"
                                                                : "must be more than twice the particle size";
    c.require(box.width > least, "container.width", why);
    c.require(box.depth > least, "container.depth", why);
  }
  c.require(std::isfinite(box.floor_z), "container.floor_z", "expected a finite number");
  c.require(p.pour.fill_fraction > 0 && p.pour.fill_fraction <= 0.5, "pour.fill_fraction", "must lie in (0, 0.5]");
  c.require(p.pour.floor_gap >= 0, "pour.floor_gap", "must be >= 0");
  c.require(p.pour.drop_speed >= 0, "pour.drop_speed", "must be >= 0");
  c.require(p.pour.drop_height >= 0 && p.pour.drop_height <= 1000, "pour.drop_height",
            "must lie in [0, 1000] particle sizes (the gap between the bed top and a batch)");
  c.require(p.pour.batch_height >= 1 && p.pour.batch_height <= 1000, "pour.batch_height",
            "must lie in [1, 1000] particle sizes (a batch's layer must hold a particle)");
  c.require(p.pour.batch_energy > 0, "pour.batch_energy",
            "must be > 0 (the kinetic energy per particle, in m g a, below which the next batch is released)");
  c.require(p.pour.batch_max_time > 0, "pour.batch_max_time", "must be > 0 s (the longest wait between batches)");
  checkSettle(c, p.pour.settle, "pour");
  checkSettle(c, p.relax, "relax");
  checkVibration(c, packing, gravity);
  c.require(gravity.norm() > 0, "gravity", "a pour needs gravity");
  const OutputConfig& o = packing.output;
  c.require(p.progress_every >= 0, "output.progress_every", "must be >= 0 (0: ten records per cycle)");
  c.require(o.checkpoint_every >= 0, "output.checkpoint_every", "must be >= 0");
  c.require(p.probe_samples >= 100, "output.probe_samples", "must be >= 100");
  c.require(o.snapshots_every_cycles >= 0, "output.snapshots_every_cycles",
            "must be >= 0 (0: only at the end of the pour and at the end)");
  const render::PackingImageSettings& image = o.png.image;
  c.require(image.width >= 16 && image.width <= 16384, "output.png.width", "must lie in 16 .. 16384 pixels");
  c.require(image.height >= 16 && image.height <= 16384, "output.png.height", "must lie in 16 .. 16384 pixels");
}

void checkExplicit(Checker& c, const ExplicitJobConfig& job) {
  c.require(!job.bodies.empty(), "bodies", R"(at least one body is required (leave "bodies" out for a vibrated-packing job))");
  if (job.duration) c.require(*job.duration > 0, "duration", "must be > 0");
  else c.require(false, "duration", "required when bodies are given");
  c.require(job.record.every_steps >= 1, "record.every_steps", "must be >= 1");
  c.require(job.initial_overlap_tolerance >= 0, "initial_overlap_tolerance", "must be >= 0");
  for (std::size_t i = 0; i < job.bodies.size(); ++i) {
    const auto& b = job.bodies[i];
    const auto path = at("bodies", i);
    checkShape(c, b.shape, at(path, "shape"));
    c.require(job.mass_model != MassModel::Solid || b.shape.type != ShapeSpec::Type::Spheres, at(path, "shape.type"),
              R"(a list of spheres has no solid form: use "mass_model": "union")");
    c.require(b.position.allFinite(), at(path, "position"), "expected 3 finite numbers");
    c.require(b.velocity.allFinite(), at(path, "velocity"), "expected 3 finite numbers");
    c.require(b.angular_velocity.allFinite(), at(path, "angular_velocity"), "expected 3 finite numbers");
    c.require(b.orientation.coeffs().allFinite() && std::abs(b.orientation.norm() - 1) < 1e-12,
              at(path, "orientation"), "expected a unit quaternion [w, x, y, z]");
  }
  for (std::size_t i = 0; i < job.walls.size(); ++i) {
    const auto& w = job.walls[i];
    const auto path = at("walls", i);
    c.require(w.point.allFinite(), at(path, "point"), "expected 3 finite numbers");
    c.require(w.normal.allFinite() && std::abs(w.normal.norm() - 1) < 1e-12, at(path, "normal"),
              "expected a unit vector");
    const auto mpath = at(path, "motion");
    c.require(w.motion.axis.allFinite() && std::abs(w.motion.axis.norm() - 1) < 1e-12, at(mpath, "axis"),
              "expected a unit vector");
    c.require(w.motion.amplitude >= 0, at(mpath, "amplitude"), "must be >= 0");
    c.require(w.motion.frequency >= 0, at(mpath, "frequency"), "must be >= 0");
    c.require(std::isfinite(w.motion.phase), at(mpath, "phase"), "expected a finite number");
  }
}

}  // namespace

std::vector<ConfigError> validateJobConfig(const JobConfig& job) {
  std::vector<ConfigError> errors;
  Checker c(errors);
  const SimulationSettings& sim = job.simulation();
  checkMaterial(c, sim.material, "material");
  checkMaterial(c, sim.wall_material, "wall_material");
  c.require(sim.gravity.allFinite(), "gravity", "expected 3 finite numbers");
  c.require(sim.time_step == 0 || sim.time_step > 0, "time_step", R"(must be > 0 or "auto")");
  if (job.isPackingJob()) checkPacking(c, job.packing(), sim.gravity);
  else checkExplicit(c, job.explicitBodies());
  c.require(sim.threads >= 0, "threads", "must be >= 0 (0: all cores)");
  return errors;
}

JobParse parseJobConfig(const json& job) {
  JobParse result;
  Reader r(result.errors);
  if (!job.is_object()) {
    r.fail("", "expected a JSON object");
    return result;
  }
  if (job.contains("bodies")) result.config.kind = ExplicitJobConfig{};
  for (const auto& item : job.items()) {
    const auto* section = std::find_if(std::begin(kSections), std::end(kSections),
                                       [&](const Section& s) { return s.key == item.key(); });
    if (section == std::end(kSections)) r.fail(item.key(), "unknown field");
    else section->read(r, item.value(), item.key(), result.config);
  }
  // Range checks on what was read; a field that could not be read has its error already, so checks on it
  // (or on what lies inside it) would only repeat that.
  for (auto& e : validateJobConfig(result.config)) {
    const bool covered = std::any_of(r.unread().begin(), r.unread().end(), [&](const std::string& path) {
      return within(e.field, path) || within(path, e.field);
    });
    if (!covered) result.errors.push_back(std::move(e));
  }
  if (result.ok() && result.config.isPackingJob()) {
    // The typed job carries its vibration complete: all of A, f and gamma, and the cycles.
    PackingJobConfig& p = result.config.packing();
    VibrationSettings& v = p.job.vibration;
    resolveVibration(v, p.job.simulation.gravity.norm(), p.vibration_input.given);
    if (p.vibration_input.duration) v.cycles = *p.vibration_input.duration * v.frequency;
  }
  return result;
}

namespace {

/// Line and column (both from 1) of the byte at `offset` (from 0) of `text`.
std::string lineColumn(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  const auto before = text.substr(0, offset);
  const auto line = 1 + std::count(before.begin(), before.end(), '\n');
  const auto last_newline = before.rfind('\n');
  const auto column = last_newline == std::string_view::npos ? offset + 1 : offset - last_newline;
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

/// The part of a nlohmann message after its "[json.exception...] ... at line L, column C: " prefix.
std::string reason(const std::string& what) {
  auto pos = what.find("column ");
  pos = what.find(": ", pos == std::string::npos ? 0 : pos);
  return pos == std::string::npos ? what : what.substr(pos + 2);
}

}  // namespace

JobParse parseJobConfigText(std::string_view text) {
  try {
    return parseJobConfig(json::parse(text));
  } catch (const json::parse_error& e) {
    // e.byte counts from 1 and points at the last character read.
    const auto offset = e.byte == 0 ? 0 : e.byte - 1;
    return {{}, {{"", lineColumn(text, offset) + ": " + reason(e.what())}}};
  } catch (const json::out_of_range& e) {
    // A number too large for a double (1e999): nlohmann names the token but not where it is.
    const std::string what = e.what();
    const auto open = what.find('\'');
    const auto close = what.rfind('\'');
    std::string where;
    if (open != std::string::npos && close > open) {
      const auto token = what.substr(open + 1, close - open - 1);
      if (const auto pos = text.find(token); pos != std::string_view::npos) where = lineColumn(text, pos) + ": ";
      return {{}, {{"", where + "number " + token + " is not a finite double"}}};
    }
    return {{}, {{"", what}}};
  } catch (const json::exception& e) {
    return {{}, {{"", e.what()}}};
  }
}

JobParse loadJobConfig(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {{}, {{"", "cannot read the job file " + path.string()}}};
  std::ostringstream text;
  text << in.rdbuf();
  return parseJobConfigText(text.str());
}

// ---- writing ----

namespace {

json toJson(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

json toJson(const Material& m) {
  json j = {{"density", m.density},
            {"youngs_modulus", m.youngs_modulus},
            {"poisson_ratio", m.poisson_ratio},
            {"sliding_friction", m.sliding_friction},
            {"rolling_friction", m.rolling_friction},
            {"damping_tangential", m.damping_tangential},
            {"damping_scope", m.damping_scope == DampingScope::Pair ? "pair" : "element"}};
  // Restitution and damping_normal are two ways of giving one thing: write the one in use.
  if (m.restitution) j["restitution"] = *m.restitution;
  else j["damping_normal"] = m.damping_normal;
  return j;
}

}  // namespace

json toJson(const ShapeSpec& s) {
  switch (s.type) {
    case ShapeSpec::Type::Sphere:
      return {{"type", "sphere"}, {"radius", s.radius}};
    case ShapeSpec::Type::Cube:
      return {{"type", "cube"},
              {"side", s.sides.x()},
              {"spheres_per_edge", s.spheres_per_edge},
              {"sphere_radius", s.sphere_radius}};
    case ShapeSpec::Type::Cuboid:
      return {{"type", "cuboid"},
              {"sides", toJson(s.sides)},
              {"spheres_per_edge", s.spheres_per_edge},
              {"sphere_radius", s.sphere_radius}};
    case ShapeSpec::Type::Spheres: {
      json spheres = json::array();
      for (std::size_t i = 0; i < s.centres.size() && i < s.radii.size(); ++i) {
        spheres.push_back({s.centres[i].x(), s.centres[i].y(), s.centres[i].z(), s.radii[i]});
      }
      return {{"type", "spheres"}, {"spheres", spheres}};
    }
  }
  return {};
}

namespace {

const char* containerTypeName(ContainerSpec::Type t) {
  return t == ContainerSpec::Type::Cylinder ? "cylinder" : t == ContainerSpec::Type::Periodic ? "periodic" : "box";
}

const char* axisName(VibrationAxis a) {
  return a == VibrationAxis::X ? "x" : a == VibrationAxis::Y ? "y" : a == VibrationAxis::Z ? "z" : "xyz";
}

json settleJson(const SettleCriterion& c) {
  return {{"settle_energy", c.energy}, {"min_time", c.min_time}, {"max_time", c.max_time}};
}

/// The vibrated-packing sections of a job.
json packingJson(const PackingJobConfig& config) {
  const PackingJob& p = config.job;
  json particle = toJson(p.particle);
  particle["shape"] = particle["type"];
  particle.erase("type");
  particle["count"] = p.count;
  json container = {{"type", containerTypeName(p.container.type)}, {"floor_z", p.container.floor_z}};
  if (p.container.type == ContainerSpec::Type::Cylinder) {
    container["diameter"] = p.container.diameter;
  } else {
    container["width"] = p.container.width;
    container["depth"] = p.container.depth;
  }
  json pour = settleJson(p.pour.settle);
  pour["fill_fraction"] = p.pour.fill_fraction;
  pour["floor_gap"] = p.pour.floor_gap;
  pour["drop_speed"] = p.pour.drop_speed;
  pour["method"] = p.pour.method == PourMethod::Batches ? "batches" : "column";
  pour["drop_height"] = p.pour.drop_height;
  pour["batch_height"] = p.pour.batch_height;
  pour["batch_energy"] = p.pour.batch_energy;
  pour["batch_max_time"] = p.pour.batch_max_time;
  const VibrationSettings& v = p.vibration;
  const VibrationGiven given = config.vibration_input.given;
  json vibration = {{"axis", axisName(v.axis)}, {"phases", {v.phases[0], v.phases[1], v.phases[2]}}};
  if (given != VibrationGiven::FrequencyGamma) vibration["amplitude"] = v.amplitude;
  if (given != VibrationGiven::AmplitudeGamma) vibration["frequency"] = v.frequency;
  if (given != VibrationGiven::AmplitudeFrequency) vibration["gamma"] = v.gamma;
  if (config.vibration_input.duration) vibration["duration"] = *config.vibration_input.duration;
  else vibration["cycles"] = v.cycles;
  const OutputConfig& o = config.output;
  const render::PackingImageSettings& image = o.png.image;
  return {{"particle", particle},
          {"container", container},
          {"pour", pour},
          {"vibration", vibration},
          {"relax", settleJson(p.relax)},
          {"output",
           {{"progress_every", p.progress_every},
            {"checkpoint_every", o.checkpoint_every},
            {"probe_samples", p.probe_samples},
            {"snapshots_every_cycles", o.snapshots_every_cycles},
            {"png",
             {{"color_by", render::imageColoringName(image.color_by)},
              {"cut", image.cut},
              {"hide_walls", image.hide_walls},
              {"width", image.width},
              {"height", image.height},
              {"snapshots", o.png.snapshots}}}}}};
}

json explicitJson(const ExplicitJobConfig& job) {
  json bodies = json::array();
  for (const auto& b : job.bodies) {
    const auto& q = b.orientation;
    bodies.push_back({{"shape", toJson(b.shape)},
                      {"position", toJson(b.position)},
                      {"orientation", {q.w(), q.x(), q.y(), q.z()}},
                      {"velocity", toJson(b.velocity)},
                      {"angular_velocity", toJson(b.angular_velocity)}});
  }
  json walls = json::array();
  for (const auto& w : job.walls) {
    walls.push_back({{"type", "plane"},
                     {"point", toJson(w.point)},
                     {"normal", toJson(w.normal)},
                     {"motion",
                      {{"axis", toJson(w.motion.axis)},
                       {"amplitude", w.motion.amplitude},
                       {"frequency", w.motion.frequency},
                       {"phase", w.motion.phase}}}});
  }
  json j = {{"bodies", bodies},
            {"walls", walls},
            {"record", {{"every_steps", job.record.every_steps}}},
            {"initial_overlap_tolerance", job.initial_overlap_tolerance}};
  if (job.duration) j["duration"] = *job.duration;
  return j;
}

}  // namespace

PackingJobConfig::PackingJobConfig() {
  job.particle.type = ShapeSpec::Type::Cube;
  job.particle.sides = Vec3::Constant(0.01);
  job.particle.spheres_per_edge = 4;
  job.particle.sphere_radius = defaultSphereRadius(job.particle);
  job.simulation.time_step = 0;  // "auto"
  resolveVibration(job.vibration, job.simulation.gravity.norm(), vibration_input.given);
}

SimulationSettings& JobConfig::simulation() {
  return isPackingJob() ? packing().job.simulation : explicitBodies().simulation;
}

const SimulationSettings& JobConfig::simulation() const {
  return isPackingJob() ? packing().job.simulation : explicitBodies().simulation;
}

json toJson(const JobConfig& job) {
  const SimulationSettings& sim = job.simulation();
  const bool packing = job.isPackingJob();
  json j = {{"version", cubepackVersion()},
            {"name", job.name},
            {"seed", packing ? job.packing().job.seed : job.explicitBodies().seed},
            {"material", toJson(sim.material)},
            {"wall_material", toJson(sim.wall_material)},
            {"mass_model", massModelName(packing ? job.packing().job.mass_model : job.explicitBodies().mass_model)},
            {"gravity", toJson(sim.gravity)},
            {"threads", sim.threads}};
  j.update(packing ? packingJson(job.packing()) : explicitJson(job.explicitBodies()));
  if (sim.time_step > 0) j["time_step"] = sim.time_step;
  else j["time_step"] = "auto";
  return j;
}

namespace {

/// Like json::dump(2), except that an array of numbers is written on one line.
void writeIndented(const json& j, int depth, std::string& out) {
  const std::string pad(2 * (depth + 1), ' ');
  const std::string close_pad(2 * depth, ' ');
  if (j.is_object() && !j.empty()) {
    out += "{\n";
    bool first = true;
    for (const auto& item : j.items()) {
      if (!first) out += ",\n";
      first = false;
      out += pad + json(item.key()).dump() + ": ";
      writeIndented(item.value(), depth + 1, out);
    }
    out += "\n" + close_pad + "}";
  } else if (j.is_array() && !j.empty()) {
    const bool flat = std::all_of(j.begin(), j.end(), [](const json& e) { return e.is_number(); });
    if (flat) {
      out += "[";
      for (std::size_t i = 0; i < j.size(); ++i) out += (i ? ", " : "") + j[i].dump();
      out += "]";
      return;
    }
    out += "[\n";
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (i) out += ",\n";
      out += pad;
      writeIndented(j[i], depth + 1, out);
    }
    out += "\n" + close_pad + "]";
  } else {
    out += j.dump();
  }
}

}  // namespace

std::string toJsonText(const JobConfig& job) {
  std::string out;
  writeIndented(toJson(job), 0, out);
  return out + "\n";
}

// Every field of a job is in its JSON form, each number exactly, so two jobs are equal when their forms are.
bool operator==(const JobConfig& a, const JobConfig& b) { return toJson(a) == toJson(b); }

std::string_view massModelName(MassModel model) { return model == MassModel::Solid ? "solid" : "union"; }

std::string_view cubepackVersion() { return CUBEPACK_VERSION; }

std::string toString(const ConfigError& error) {
  return error.field.empty() ? error.message : error.field + ": " + error.message;
}

}  // namespace cubepack
