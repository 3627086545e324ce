#include "cubepack/jobs/study_results.hpp"

#include "cubepack/jobs/atomic_file.hpp"
#include "cubepack/jobs/json_number.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

namespace cubepack {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

enum Quantity {
  kLoose, kLooseError, kLooseHull, kLooseHullError, kLooseSphereUnion, kLooseSphereUnionError, kLooseWholeBed,
  kLooseP4,
  kFinal, kFinalError, kFinalHull, kFinalHullError, kFinalSphereUnion, kFinalSphereUnionError, kFinalWholeBed,
  kGain, kMeanCn, kP4, kS2, kFaceFace, kEdgeFace, kVertexFace, kBedHeight, kCubes, kP4Random,
  kSideAligned, kFloorAligned, kTimeStep, kSimulatedTime, kWallTime, kQuantityCount
};

/// A number in a CSV field: ten significant digits, empty when not finite.
std::string csvNumber(double v) {
  if (!std::isfinite(v)) return "";
  char text[40];
  std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

/// A CSV field, quoted when it holds a comma, a quote or a line break.
std::string field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

const char* memberStatusName(MemberStatus status) {
  switch (status) {
    case MemberStatus::Queued: return "queued";
    case MemberStatus::Running: return "running";
    case MemberStatus::Done: return "done";
    case MemberStatus::Failed: return "failed";
    case MemberStatus::Cancelled: return "cancelled";
  }
  return "?";
}

const std::vector<std::string>& memberQuantityNames() {
  static const std::vector<std::string> names = {
      "loose_density", "loose_density_error", "loose_hull", "loose_hull_error", "loose_sphere_union",
      "loose_sphere_union_error", "loose_whole_bed", "loose_p4",
      "final_density", "final_density_error", "final_hull", "final_hull_error", "final_sphere_union",
      "final_sphere_union_error", "final_whole_bed",
      "density_gain", "mean_cn", "p4", "s2", "face_face", "edge_face", "vertex_face", "bed_height",
      "cubes_in_region", "p4_random", "side_aligned", "floor_aligned", "time_step", "simulated_time", "wall_time"};
  return names;
}

int memberQuantity(const std::string& name) {
  const auto& names = memberQuantityNames();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw std::out_of_range("no member quantity is named " + name);
  return static_cast<int>(it - names.begin());
}

double p4RandomLimit(int cubes) { return cubes > 0 ? kP4RandomBand * std::sqrt(4.0 / (21.0 * cubes)) : kNaN; }

MemberRow pendingRow(const StudyMember& member, const std::string& pour, MemberStatus status, const std::string& error) {
  MemberRow row;
  row.index = member.index;
  row.point = member.point;
  row.name = member.name;
  for (const auto& v : member.values) row.values.push_back(studyValueText(v));
  row.seed = member.seed;
  row.pour = pour;
  row.status = status;
  row.quantities.assign(kQuantityCount, kNaN);
  row.error = error;
  return row;
}

MemberRow memberRow(const StudyMember& member, const std::string& pour, const PackingResult& r) {
  MemberRow row = pendingRow(member, pour, MemberStatus::Done);
  auto& q = row.quantities;
  const analysis::PackingAnalysis &loose = r.loose, &fin = r.final_packing;
  q[kLoose] = loose.density.solid;
  q[kLooseError] = loose.density.solid_error;
  q[kLooseHull] = loose.density.hull;
  q[kLooseHullError] = loose.density.hull_error;
  q[kLooseSphereUnion] = loose.density.sphere_union;
  q[kLooseSphereUnionError] = loose.density.sphere_union_error;
  q[kLooseWholeBed] = loose.whole_bed_density;
  q[kLooseP4] = loose.orientation.p4;
  q[kFinal] = fin.density.solid;
  q[kFinalError] = fin.density.solid_error;
  q[kFinalHull] = fin.density.hull;
  q[kFinalHullError] = fin.density.hull_error;
  q[kFinalSphereUnion] = fin.density.sphere_union;
  q[kFinalSphereUnionError] = fin.density.sphere_union_error;
  q[kFinalWholeBed] = fin.whole_bed_density;
  q[kGain] = fin.density.solid - loose.density.solid;
  q[kMeanCn] = fin.coordination.mean_in_region;
  q[kP4] = fin.orientation.p4;
  q[kS2] = fin.orientation.s2;
  const auto& t = fin.contact_types;
  double pairs = 0;
  for (const long c : t.counts) pairs += static_cast<double>(c);
  auto fraction = [&](analysis::ContactType type) { return pairs > 0 ? t.count(type) / pairs : kNaN; };
  q[kFaceFace] = fraction(analysis::ContactType::FaceFace);
  q[kEdgeFace] = fraction(analysis::ContactType::EdgeFace);
  q[kVertexFace] = fraction(analysis::ContactType::VertexFace);
  q[kBedHeight] = fin.bed.height;
  const int cubes = static_cast<int>(fin.orientation.bodies.size());
  q[kCubes] = cubes;
  // A poured bed is not isotropic (cubes land face-down more often than at random: P4 0.1-0.2 for a few hundred
  // cubes), and the paper counts it as random: order is what vibration adds to the pour's own P4.
  q[kP4Random] = std::isfinite(loose.orientation.p4) ? loose.orientation.p4 + p4RandomLimit(cubes) : kNaN;
  // The cubes whose centres lie within a of a side wall or of the floor: their first layer of cubes.
  q[kSideAligned] = analysis::alignedWithin(fin.wall_order.side, fin.length_scale);
  q[kFloorAligned] = analysis::alignedWithin(fin.wall_order.floor, fin.length_scale);
  q[kTimeStep] = r.time_step;
  q[kSimulatedTime] = r.series.empty() ? kNaN : r.series.back().time;
  q[kWallTime] = r.wall_time;
  return row;
}

StudySummary summarizeStudy(const StudyParse& study, const std::vector<MemberRow>& rows) {
  StudySummary out;
  std::map<int, std::vector<const MemberRow*>> by_point;
  for (const StudyMember& m : study.members) by_point[m.point];
  for (const MemberRow& row : rows)
    if (row.status == MemberStatus::Done) by_point[row.point].push_back(&row);
  for (const auto& [point, members] : by_point) {
    StudyPoint p;
    p.point = point;
    for (const StudyMember& m : study.members)
      if (m.point == point) {
        p.values = m.values;
        break;
      }
    p.members = static_cast<int>(members.size());
    p.mean.assign(kQuantityCount, kNaN);
    p.sd.assign(kQuantityCount, kNaN);
    p.count.assign(kQuantityCount, 0);
    for (int k = 0; k < kQuantityCount; ++k) {
      double sum = 0;
      int n = 0;
      for (const MemberRow* m : members)
        if (std::isfinite(m->quantities[k])) sum += m->quantities[k], ++n;
      p.count[k] = n;
      if (n == 0) continue;
      p.mean[k] = sum / n;
      if (n < 2) continue;
      double ss = 0;
      for (const MemberRow* m : members)
        if (std::isfinite(m->quantities[k])) ss += (m->quantities[k] - p.mean[k]) * (m->quantities[k] - p.mean[k]);
      p.sd[k] = std::sqrt(ss / (n - 1));
    }
    out.points.push_back(std::move(p));
  }

  // RLP: the loose density of every pour, each pour counted once (its members share it).
  std::map<std::string, double> pours;
  for (const MemberRow& row : rows)
    if (row.status == MemberStatus::Done && std::isfinite(row.quantities[kLoose])) pours[row.pour] = row.quantities[kLoose];
  if (!pours.empty()) {
    PackingEstimate rlp;
    double sum = 0;
    for (const auto& [pour, density] : pours) sum += density;
    rlp.count = static_cast<int>(pours.size());
    rlp.value = sum / rlp.count;
    double ss = 0;
    for (const auto& [pour, density] : pours) ss += (density - rlp.value) * (density - rlp.value);
    rlp.sd = rlp.count > 1 ? std::sqrt(ss / (rlp.count - 1)) : kNaN;
    rlp.rule = "mean and sd of the loose density (true cube, sampling region) over the study's pours";
    out.rlp = rlp;
  }
  // RCP: the densest point that is still random: its mean P4 within the random baseline.
  const StudyPoint* best = nullptr;
  int ordered = 0;
  for (const StudyPoint& p : out.points) {
    if (!std::isfinite(p.mean[kFinal]) || !std::isfinite(p.mean[kP4]) || !std::isfinite(p.mean[kP4Random])) continue;
    if (p.mean[kP4] > p.mean[kP4Random]) {
      ++ordered;
      continue;
    }
    if (!best || p.mean[kFinal] > best->mean[kFinal]) best = &p;
  }
  if (best) {
    PackingEstimate rcp;
    rcp.value = best->mean[kFinal];
    rcp.sd = best->sd[kFinal];
    rcp.count = best->count[kFinal];
    rcp.point = best->point;
    rcp.rule = "highest mean final density (true cube, sampling region) among the points whose mean P4 stays within "
               "the random baseline (the P4 of their pours plus " + csvNumber(kP4RandomBand) +
               " sd of the P4 of as many random cubes)";
    out.rcp = rcp;
  } else {
    out.rcp_missing = ordered > 0 ? "every finished point has ordered beyond the random baseline of P4"
                                  : "no point has finished with a final density and P4";
  }
  return out;
}

void writeMembersCsv(const std::filesystem::path& path, const StudyConfig& study, const std::vector<MemberRow>& rows) {
  std::string text = "member,name";
  for (std::size_t k = 0; k < study.axes.size(); ++k) (text += ',') += field(study.axes[k].field);
  text += ",seed,pour,status";
  for (const auto& q : memberQuantityNames()) (text += ',') += q;
  text += ",error\n";
  for (const MemberRow& r : rows) {
    text += std::to_string(r.index) + "," + field(r.name);
    for (const auto& v : r.values) (text += ',') += field(v);
    (text += ',') += std::to_string(r.seed) + "," + field(r.pour) + "," + memberStatusName(r.status);
    for (const double q : r.quantities) (text += ',') += csvNumber(q);
    (text += ',') += field(r.error) + "\n";
  }
  writeTextAtomically(path, text);
}

void writeSummaryCsv(const std::filesystem::path& path, const StudyConfig& study, const StudySummary& summary) {
  std::string text = "point";
  for (const auto& axis : study.axes) (text += ',') += field(axis.field);
  text += ",members";
  for (const auto& q : memberQuantityNames()) (text += ',') += q + "_mean," + q + "_sd," + q + "_n";
  text += "\n";
  for (const StudyPoint& p : summary.points) {
    text += std::to_string(p.point);
    for (const auto& v : p.values) (text += ',') += field(studyValueText(v));
    (text += ',') += std::to_string(p.members);
    for (int k = 0; k < kQuantityCount; ++k)
      (text += ',') += csvNumber(p.mean[k]) + "," + csvNumber(p.sd[k]) + "," + std::to_string(p.count[k]);
    text += "\n";
  }
  writeTextAtomically(path, text);
}

nlohmann::ordered_json summaryJson(const StudyConfig& study, const StudySummary& summary) {
  using oj = nlohmann::ordered_json;
  oj points = oj::array();
  for (const StudyPoint& p : summary.points) {
    oj values = oj::object();
    for (std::size_t k = 0; k < study.axes.size(); ++k) values[study.axes[k].field] = oj::parse(p.values[k].dump());
    oj quantities = oj::object();
    for (int k = 0; k < kQuantityCount; ++k)
      quantities[memberQuantityNames()[k]] = {{"mean", jsonNumber<oj>(p.mean[k])}, {"sd", jsonNumber<oj>(p.sd[k])}, {"n", p.count[k]}};
    points.push_back({{"point", p.point}, {"values", values}, {"members", p.members}, {"quantities", quantities}});
  }
  auto estimate = [&](const std::optional<PackingEstimate>& e, const std::string& missing) -> oj {
    if (!e) return {{"value", nullptr}, {"why_none", missing}};
    oj j = {{"value", e->value}, {"sd", jsonNumber<oj>(e->sd)}, {"n", e->count}, {"rule", e->rule}};
    if (e->point >= 0) {
      j["point"] = e->point;
      for (const StudyPoint& p : summary.points)
        if (p.point == e->point)
          for (std::size_t k = 0; k < study.axes.size(); ++k) j["values"][study.axes[k].field] = oj::parse(p.values[k].dump());
    }
    return j;
  };
  oj j;
  j["study"] = study.name;
  j["error_bars"] = "sd over the seeds of a point (n - 1), not the sampling error of one packing";
  j["rlp"] = estimate(summary.rlp, "no pour has finished");
  j["rcp"] = estimate(summary.rcp, summary.rcp_missing);
  j["points"] = points;
  return j;
}

}  // namespace cubepack
