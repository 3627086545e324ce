#pragma once
// Everything docs/physics.md §6 measures of one packing, from a Snapshot alone (docs/analysis.md).
#include "cubepack/analysis/bed_height.hpp"
#include "cubepack/analysis/contact_types.hpp"
#include "cubepack/analysis/coordination.hpp"
#include "cubepack/analysis/orientation_order.hpp"
#include "cubepack/analysis/packing_density.hpp"
#include "cubepack/analysis/radial_distribution.hpp"
#include "cubepack/analysis/sampling_region.hpp"
#include "cubepack/analysis/wall_order.hpp"

namespace cubepack::analysis {

struct AnalysisSettings {
  double length_scale = 0;          ///< the length a (m); 0: lengthScale(snapshot), the cube edge
  BedHeightSettings bed;
  SamplingRegionSettings region;
  DensitySettings density;
  RdfSettings rdf;
  ContactTypeSettings contact_types;
  WallOrderSettings wall_order;
  int threads = 0;                  ///< OpenMP threads (-); 0: OpenMP's default. Results do not depend on it.
};

struct PackingAnalysis {
  double length_scale = 0;          ///< a (m)
  BedHeight bed;                    ///< bed height above the floor (m)
  SamplingRegion region;            ///< where density, CN, RDF and order are measured
  PackingDensity density;           ///< headline: density.solid, true cubes in the region (-)
  double whole_bed_density = 0;     ///< true-solid volume / (section area x bed height) (-)
  Coordination coordination;        ///< headline: coordination.mean_in_region (-)
  RadialDistribution rdf;
  OrientationOrder orientation;     ///< cubes whose centre lies in the region
  OrientationOrder orientation_all; ///< all cubes
  ContactTypes contact_types;       ///< all touching cube pairs
  WallOrderProfile wall_order;      ///< order layer by layer from the side walls and the floor
};

[[nodiscard]] PackingAnalysis analyzePacking(const Snapshot& snapshot, const AnalysisSettings& settings = {});

}  // namespace cubepack::analysis
