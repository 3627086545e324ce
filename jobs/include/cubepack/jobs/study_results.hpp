#pragma once
// The numbers of a study: one row per member (members.csv), grouped over seeds into one point per combination
// of values (summary.csv, summary.json) with the mean, standard deviation and count of each quantity, and the
// random loose and random close packing read from them (docs/analysis.md, "Studies").
//
// The error bar of a study is the seed scatter: the standard deviation over the seeds of a point, not the
// sampling error of one packing.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cubepack/jobs/packing_result.hpp"
#include "cubepack/jobs/study_config.hpp"

namespace cubepack {

enum class MemberStatus { Queued, Running, Done, Failed, Cancelled };
[[nodiscard]] const char* memberStatusName(MemberStatus status);

/// The quantities of a member, in the order of members.csv's columns (densities true cube unless named
/// hull, sphere_union or whole_bed; fractions of the touching cube pairs; loose_p4 the pour's cubatic order;
/// p4_random the largest final P4 still counted random: loose_p4 plus what as many randomly oriented cubes may show,
/// see p4RandomLimit).
[[nodiscard]] const std::vector<std::string>& memberQuantityNames();
/// The index of quantity `name` in memberQuantityNames(); throws std::out_of_range for an unknown name.
[[nodiscard]] int memberQuantity(const std::string& name);

/// One member's row: who it is, how it went, and its quantities (NaN when it has none).
struct MemberRow {
  int index = 0;
  int point = 0;
  std::string name;
  std::vector<std::string> values;  ///< its values, as text, one per axis
  int seed = 1;
  std::string pour;                 ///< the pour it started from
  MemberStatus status = MemberStatus::Queued;
  std::vector<double> quantities;   ///< as memberQuantityNames()
  std::string error;                ///< why it failed
};

/// The row of a finished member; `wall_time` (s) is the member's own.
[[nodiscard]] MemberRow memberRow(const StudyMember& member, const std::string& pour, const PackingResult& result);
/// The row of a member that has not finished (quantities NaN).
[[nodiscard]] MemberRow pendingRow(const StudyMember& member, const std::string& pour, MemberStatus status,
                                   const std::string& error = {});

/// One point of the study: its members' quantities over the seeds.
struct StudyPoint {
  int point = 0;
  std::vector<nlohmann::json> values;   ///< one per axis
  int members = 0;                      ///< finished members (-)
  std::vector<double> mean, sd;         ///< per quantity; sd over seeds (n - 1), NaN for fewer than two
  std::vector<int> count;               ///< finite values per quantity
};

/// A packing read from the study: value +- sd over its packings, and where it was found.
struct PackingEstimate {
  double value = 0, sd = 0;
  int count = 0;        ///< packings (pours, or seeds of the point) it is the mean of
  int point = -1;       ///< for RCP: the point (-1 for RLP, which is over all pours)
  std::string rule;     ///< how it was read
};

struct StudySummary {
  std::vector<StudyPoint> points;
  std::optional<PackingEstimate> rlp, rcp;
  std::string rcp_missing;  ///< why there is no RCP estimate, when there is none
};

/// Group the rows (finished ones only) over seeds and read the RLP and RCP estimates.
[[nodiscard]] StudySummary summarizeStudy(const StudyParse& study, const std::vector<MemberRow>& rows);

/// members.csv: a header, then one row per member in the study's order.
void writeMembersCsv(const std::filesystem::path& path, const StudyConfig& study, const std::vector<MemberRow>& rows);
/// summary.csv: one row per point: its values, then mean, sd and n of each quantity.
void writeSummaryCsv(const std::filesystem::path& path, const StudyConfig& study, const StudySummary& summary);
/// summary.json: the points as summary.csv has them, and the RLP and RCP estimates with their rules.
[[nodiscard]] nlohmann::ordered_json summaryJson(const StudyConfig& study, const StudySummary& summary);

/// The largest cubatic order P4 that n randomly oriented cubes show (docs/analysis.md, "Studies"): P4, the
/// maximum over directions of a field whose sd is sqrt(4 / (21 n)), lies about 2.3 of these sds above zero for
/// random orientations, with a spread of about 0.6 sd; kP4RandomBand sds is then the random baseline's top.
inline constexpr double kP4RandomBand = 3.5;
[[nodiscard]] double p4RandomLimit(int cubes);

}  // namespace cubepack
