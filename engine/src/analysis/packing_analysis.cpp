#include "cubepack/analysis/packing_analysis.hpp"

#include "cubepack/analysis/body_geometry.hpp"
#include "cubepack/analysis/container_frame.hpp"

namespace cubepack::analysis {

PackingAnalysis analyzePacking(const Snapshot& snapshot, const AnalysisSettings& settings) {
  PackingAnalysis result;
  const int threads = settings.threads;
  const double a = settings.length_scale > 0 ? settings.length_scale : lengthScale(snapshot);
  result.length_scale = a;
  result.bed = bedHeight(snapshot, a, settings.bed, threads);
  result.region = samplingRegion(snapshot, result.bed.height, a, settings.region);
  result.density = packingDensity(snapshot, result.region, settings.density, threads);
  result.whole_bed_density = wholeBedDensity(snapshot, result.bed.height);
  result.coordination = coordination(snapshot, result.region);
  result.rdf = radialDistribution(snapshot, result.region, a, settings.rdf, threads);

  const ContainerFrame frame = containerFrame(snapshot);
  std::vector<int> all, inside;
  for (int b = 0; b < snapshot.bodyCount(); ++b) {
    all.push_back(b);
    if (result.region.contains(frame.wrap(snapshot.position[b]))) inside.push_back(b);
  }
  result.orientation = orientationOrder(snapshot, inside);
  result.orientation_all = orientationOrder(snapshot, all);
  result.contact_types = contactTypes(snapshot, settings.contact_types);
  result.wall_order = wallOrderProfile(snapshot, a, result.bed.height, settings.wall_order);
  return result;
}

}  // namespace cubepack::analysis
