#include "cubepack/server/job_estimate.hpp"

namespace cubepack::server {

using nlohmann::json;

namespace {

/// Shapes kept at most; past that the oldest measurements are dropped (a client that tries many shapes).
constexpr std::size_t kMaxShapes = 64;

}  // namespace

double ThroughputGauge::of(const PackingJobConfig& job) {
  const std::string key = toJson(job.job.particle).dump();
  std::lock_guard lock(mutex_);
  if (const auto found = rates_.find(key); found != rates_.end()) return found->second;
  const double rate = measureThroughput(job);
  if (rates_.size() >= kMaxShapes) rates_.clear();
  rates_.emplace(key, rate);
  return rate;
}

json jobEstimateJson(const JobConfig& config, const JobAssessment& assessment, double throughput) {
  const PackingJob& job = config.packing().job;
  json limits = json::array();
  json element_spheres;  // the count weighed before anything is built; the exact one when the cost is known
  for (const LimitCheck& check : assessment.checks) {
    json row = {{"quantity", check.quantity},
                {"flag", check.flag},
                {"value", check.value},
                {"limit", check.limit},
                {"exceeded", check.refusal.has_value()}};
    if (check.refusal) {
      row["field"] = check.refusal->field;
      row["error"] = check.refusal->message;
    }
    if (check.quantity == "element_spheres") element_spheres = static_cast<long>(check.value);
    limits.push_back(row);
  }
  json out = {{"name", config.name},
              {"accepted", assessment.refusals().empty()},
              {"particles", job.count},
              {"element_spheres", element_spheres},
              {"longest_simulated_time",
               job.pour.settle.max_time + job.vibration.duration() + job.relax.max_time},
              {"surface_spheres", nullptr},
              {"memory_bytes", nullptr},
              {"time_step", nullptr},
              {"simulated_time", nullptr},
              {"steps", nullptr},
              {"sphere_steps", nullptr},
              {"throughput", throughput > 0 ? json(throughput) : json()},
              {"wall_time", nullptr},
              {"limits", limits}};
  if (const auto& cost = assessment.cost) {
    out["element_spheres"] = cost->element_spheres;
    out["surface_spheres"] = cost->surface_spheres;
    out["memory_bytes"] = cost->memory_bytes;
    out["time_step"] = cost->time_step;
    out["simulated_time"] = cost->simulated_time;
    out["steps"] = cost->steps;
    out["sphere_steps"] = cost->sphere_steps;
    if (throughput > 0) out["wall_time"] = cost->sphere_steps / throughput;
  }
  return out;
}

json jobEstimateSchema() {
  const json number = {{"type", "number"}};
  auto nullable = [](const char* description) {
    return json{{"type", "number"}, {"nullable", true}, {"description", description}};
  };
  const json limit = {
      {"type", "object"},
      {"required", {"quantity", "flag", "value", "limit", "exceeded"}},
      {"properties",
       {{"quantity",
         {{"type", "string"},
          {"enum", {"particles", "longest_simulated_time", "element_spheres", "memory_bytes", "sphere_steps"}}}},
        {"flag", {{"type", "string"}, {"description", "the server flag that sets the limit, e.g. --max-particles"}}},
        {"value", {{"type", "number"}, {"description", "the job's, in the unit of the limit"}}},
        {"limit", number},
        {"exceeded", {{"type", "boolean"}}},
        {"field", {{"type", "string"}, {"description", "when exceeded: the field to change"}}},
        {"error", {{"type", "string"}, {"description", "when exceeded: the message POST /api/jobs answers with"}}}}}};
  return {{"type", "object"},
          {"properties",
           {{"name", {{"type", "string"}}},
            {"accepted", {{"type", "boolean"}, {"description", "false when a limit would refuse the job"}}},
            {"particles", {{"type", "integer"}}},
            {"element_spheres", {{"type", "integer"}, {"description", "every element sphere of every particle"}}},
            {"surface_spheres", nullable("those in the contact search")},
            {"memory_bytes", nullable("estimated peak memory (bytes)")},
            {"time_step", nullable("as the job will resolve it (s)")},
            {"simulated_time", nullable("expected: the fall, pour.min_time, the vibration, relax.min_time (s)")},
            {"longest_simulated_time", {{"type", "number"}, {"description", "pour.max_time + vibration + relax.max_time (s)"}}},
            {"steps", nullable("expected time steps")},
            {"sphere_steps", nullable("surface spheres x expected steps")},
            {"throughput", nullable("sphere-steps/s of one thread on this server, measured once per particle shape")},
            {"wall_time", nullable("sphere_steps / throughput: about this long on one thread (s)")},
            {"limits", {{"type", "array"}, {"items", limit},
                        {"description", "each limit of this server weighed, in order; memory and sphere-steps only "
                                        "when the particles and element spheres are within theirs"}}}}},
          {"description",
           "The nullable numbers are null when the particles or element spheres are over their limits: the "
           "particles are then not inserted to find them."}};
}

}  // namespace cubepack::server
