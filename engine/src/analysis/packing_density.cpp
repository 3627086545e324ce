#include "cubepack/analysis/packing_density.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "cubepack/analysis/body_geometry.hpp"
#include "cubepack/analysis/body_grid.hpp"
#include "cubepack/analysis/container_frame.hpp"

namespace cubepack::analysis {

namespace {

// SplitMix64: a small counter-based generator, so that every chunk of samples has its own stream fixed by the
// seed and the chunk index, whatever thread draws it.
struct SplitMix {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

constexpr long kChunk = 4096;

}  // namespace

PackingDensity packingDensity(const Snapshot& snapshot, const SamplingRegion& region, const DensitySettings& settings,
                              int threads) {
  PackingDensity result;
  result.region_volume = region.volume();
  if (region.empty() || settings.samples <= 0) {
    result.solid = result.hull = result.sphere_union = std::numeric_limits<double>::quiet_NaN();
    return result;
  }
  const std::vector<ShapeGeometry> shapes = shapeGeometries(snapshot);
  const std::vector<PlacedBody> bodies = placeBodies(snapshot, shapes, region.lo, region.hi);
  double reach = 0;
  for (const PlacedBody& b : bodies) reach = std::max(reach, b.shape->reach);
  // Cells about a body's reach wide: a body is listed in at most 27 and a cell holds a few bodies, so each
  // sample costs O(1) and the whole O(samples + N).
  const double cell = std::max(reach, 1e-3 * (region.hi - region.lo).maxCoeff());
  const BodyGrid grid(bodies, region.lo, region.hi, Vec3::Constant(cell));

  const long n = settings.samples;
  const long chunks = (n + kChunk - 1) / kChunk;
  const bool cylinder = region.shape == SamplingRegion::Shape::Cylinder;
  // The hull is computed for every body or for none (a cluster that is not a box lattice).
  const bool with_hull = std::all_of(shapes.begin(), shapes.end(), [](const ShapeGeometry& g) {
    return std::isfinite(g.hull_volume);
  });
  long in_solid = 0, in_hull = 0, in_union = 0;
#pragma omp parallel for num_threads(threads > 0 ? threads : omp_get_max_threads()) schedule(static) \
    reduction(+ : in_solid, in_hull, in_union)
  for (long c = 0; c < chunks; ++c) {
    // The chunk's stream starts at a hash of (seed, chunk), far from every other chunk's in the 2^64 cycle.
    SplitMix mix{settings.seed};
    SplitMix rng{mix.next() ^ SplitMix{static_cast<std::uint64_t>(c)}.next()};
    const long end = std::min(n, (c + 1) * kChunk);
    for (long s = c * kChunk; s < end; ++s) {
      Vec3 p;
      if (cylinder) {
        // Uniform on the disc: r = R sqrt(u) has the area density.
        const double rho = region.radius * std::sqrt(rng.uniform()), phi = 2 * kPi * rng.uniform();
        p = Vec3(region.centre_x + rho * std::cos(phi), region.centre_y + rho * std::sin(phi), 0);
      } else {
        p.x() = region.lo.x() + (region.hi.x() - region.lo.x()) * rng.uniform();
        p.y() = region.lo.y() + (region.hi.y() - region.lo.y()) * rng.uniform();
      }
      p.z() = region.lo.z() + (region.hi.z() - region.lo.z()) * rng.uniform();
      bool solid = false, hull = false, sphere_union = false;
      for (int e : grid.candidates(p)) {
        const PlacedBody& b = bodies[e];
        if ((p - b.centre).squaredNorm() > b.shape->reach * b.shape->reach) continue;
        if (!solid) solid = b.insideSolid(p);
        if (!hull) hull = b.insideHull(p);
        if (!sphere_union) sphere_union = b.insideSphereUnion(p);
        if (solid && hull && sphere_union) break;
      }
      in_solid += solid;
      in_hull += hull;
      in_union += sphere_union;
    }
  }
  result.samples = n;
  result.solid = static_cast<double>(in_solid) / n;
  result.sphere_union = static_cast<double>(in_union) / n;
  result.hull = with_hull ? static_cast<double>(in_hull) / n : std::numeric_limits<double>::quiet_NaN();
  const auto error = [n](double f) { return std::isfinite(f) ? std::sqrt(f * (1 - f) / n) : 0.0; };
  result.solid_error = error(result.solid);
  result.hull_error = error(result.hull);
  result.sphere_union_error = error(result.sphere_union);
  return result;
}

double wholeBedDensity(const Snapshot& snapshot, double bed_height) {
  const std::vector<ShapeGeometry> shapes = shapeGeometries(snapshot);
  double volume = 0;
  for (int s : snapshot.shape) volume += shapes.at(s).volume;
  const double bed = containerFrame(snapshot).area() * bed_height;
  return bed > 0 ? volume / bed : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace cubepack::analysis
