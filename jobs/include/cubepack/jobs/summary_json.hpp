#pragma once
// summary.json: the headline numbers of a finished vibrated-packing job (docs/architecture.md, "A job's outputs"),
// written from its PackingResult. Non-finite numbers (an empty sampling region gives NaN) are written as null;
// `units` maps each field to its unit.
#include <string>

#include <nlohmann/json.hpp>

#include "cubepack/analysis/packing_analysis.hpp"
#include "cubepack/jobs/packing_result.hpp"

namespace cubepack {

/// The summary.json document of the job named `job_name`.
[[nodiscard]] nlohmann::json summaryJson(const std::string& job_name, const PackingResult& result);

/// The measures of one packing as summary.json writes those of the final packing (density, coordination,
/// rdf, order, contact_types, bed_height, units), for `cubepack analyze`.
[[nodiscard]] nlohmann::json packingAnalysisJson(const analysis::PackingAnalysis& packing);

}  // namespace cubepack
