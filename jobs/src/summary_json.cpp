#include "cubepack/jobs/summary_json.hpp"

#include <cmath>

#include "cubepack/jobs/json_number.hpp"

namespace cubepack {

namespace {

using nlohmann::json;

json numbers(const std::vector<double>& xs) {
  json out = json::array();
  for (double x : xs) out.push_back(jsonNumber(x));
  return out;
}

json density(const analysis::PackingAnalysis& a) {
  return {{"solid", jsonNumber(a.density.solid)},
          {"solid_error", jsonNumber(a.density.solid_error)},
          {"hull", jsonNumber(a.density.hull)},
          {"hull_error", jsonNumber(a.density.hull_error)},
          {"sphere_union", jsonNumber(a.density.sphere_union)},
          {"sphere_union_error", jsonNumber(a.density.sphere_union_error)},
          {"whole_bed", jsonNumber(a.whole_bed_density)},
          {"samples", a.density.samples}};
}

json wallOrderLayers(const std::vector<analysis::WallOrderLayer>& layers) {
  json out = {{"distance", json::array()}, {"cubes", json::array()}, {"p4", json::array()}, {"aligned", json::array()}};
  for (const auto& layer : layers) {
    out["distance"].push_back(jsonNumber(layer.distance));
    out["cubes"].push_back(layer.cubes);
    out["p4"].push_back(jsonNumber(layer.p4));
    out["aligned"].push_back(jsonNumber(layer.aligned));
  }
  return out;
}

json wallOrder(const analysis::WallOrderProfile& w) {
  constexpr double kDegree = 3.14159265358979323846 / 180;
  return {{"layer_width", jsonNumber(w.layer_width)},
          {"alignment_angle_deg", jsonNumber(w.alignment_angle / kDegree)},
          {"aligned_random", jsonNumber(analysis::randomAlignedFraction(w.alignment_angle))},
          {"side", wallOrderLayers(w.side)},
          {"floor", wallOrderLayers(w.floor)}};
}

/// The structure of a packing: coordination, rdf, order, contact_types, wall_order and bed_height.
json structure(const analysis::PackingAnalysis& f) {
  const analysis::ContactTypes& t = f.contact_types;
  return {{"coordination",
           {{"mean_in_region", jsonNumber(f.coordination.mean_in_region)},
            {"mean", jsonNumber(f.coordination.mean)},
            {"histogram", f.coordination.histogram},
            {"bodies_touching_walls", f.coordination.bodies_touching_walls}}},
          {"rdf", {{"r", numbers(f.rdf.r)}, {"g", numbers(f.rdf.g)}}},
          {"order",
           {{"p4", jsonNumber(f.orientation.p4)},
            {"s2", jsonNumber(f.orientation.s2)},
            {"p4_all", jsonNumber(f.orientation_all.p4)},
            {"s2_all", jsonNumber(f.orientation_all.s2)}}},
          {"contact_types",
           {{"face_face", t.count(analysis::ContactType::FaceFace)},
            {"edge_face", t.count(analysis::ContactType::EdgeFace)},
            {"vertex_face", t.count(analysis::ContactType::VertexFace)},
            {"edge_edge", t.count(analysis::ContactType::EdgeEdge)},
            {"other", t.count(analysis::ContactType::Other)}}},
          {"wall_order", wallOrder(f.wall_order)},
          {"bed_height", jsonNumber(f.bed.height)}};
}

const json& structureUnits() {
  static const json units = {{"coordination", "-"}, {"rdf.r", "m"},         {"rdf.g", "-"},
                             {"order", "-"},        {"contact_types", "-"}, {"bed_height", "m"},
                             {"wall_order.layer_width", "m"}, {"wall_order.*.distance", "m"}, {"wall_order.*.aligned", "-"}};
  return units;
}

}  // namespace

Throughput throughput(const Snapshot& snapshot, long steps, double wall_time) {
  double spheres = 0;
  for (int id : snapshot.shape) spheres += static_cast<double>(snapshot.shapes.at(static_cast<std::size_t>(id)).radii.size());
  if (!(wall_time > 0)) return {};
  const double per_s = static_cast<double>(steps) / wall_time;
  return {spheres * per_s, snapshot.bodyCount() * per_s};
}

json packingAnalysisJson(const analysis::PackingAnalysis& packing) {
  json j = structure(packing);
  j["density"] = density(packing);
  j["units"] = structureUnits();
  j["units"]["density"] = "-";
  return j;
}

json summaryJson(const std::string& job_name, const PackingResult& in) {
  const analysis::PackingAnalysis& f = in.final_packing;
  json summary = structure(f);
  summary["job"] = job_name;
  summary["loose_density"] = density(in.loose);
  summary["final_density"] = density(f);
  summary["density_gain"] = jsonNumber(f.density.solid - in.loose.density.solid);
  summary["max_overlap"] = jsonNumber(in.max_overlap);
  summary["max_overlap_fraction_of_a"] = jsonNumber(in.max_overlap_fraction_of_a);
  summary["wall_time_s"] = jsonNumber(in.wall_time);
  summary["steps"] = in.steps;
  summary["time_step"] = jsonNumber(in.time_step);
  summary["element_sphere_steps_per_s"] = jsonNumber(in.element_sphere_steps_per_s);
  summary["body_steps_per_s"] = jsonNumber(in.body_steps_per_s);
  summary["settle_timed_out"] = in.settle_timed_out;
  summary["progress_records"] = in.series.size();
  json units = structureUnits();
  units.update({{"loose_density", "-"},
                {"final_density", "-"},
                {"density_gain", "-"},
                {"max_overlap", "m"},
                {"max_overlap_fraction_of_a", "-"},
                {"wall_time_s", "s"},
                {"steps", "-"},
                {"time_step", "s"},
                {"element_sphere_steps_per_s", "1/s"},
                {"body_steps_per_s", "1/s"},
                {"progress_records", "-"}});
  summary["units"] = units;
  return summary;
}

}  // namespace cubepack
