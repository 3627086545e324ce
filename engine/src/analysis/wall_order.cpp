#include "cubepack/analysis/wall_order.hpp"

#include <algorithm>
#include <cmath>

#include "cubepack/analysis/container_frame.hpp"

namespace cubepack::analysis {

namespace {

/// Distance of a centre from the nearest side wall, and that wall's normal (into the container).
struct SideDistance {
  double distance = 0;
  Vec3 normal = Vec3::UnitX();
};

SideDistance sideDistance(const ContainerFrame& frame, const Vec3& p) {
  const double x = p.x() - frame.centre_x, y = p.y() - frame.centre_y;
  if (frame.cylinder()) {
    const double r = std::hypot(x, y);
    const Vec3 radial = r > 0 ? Vec3(x / r, y / r, 0) : Vec3::UnitX();
    return {frame.radius - r, -radial};
  }
  SideDistance best{frame.width / 2 + x, Vec3::UnitX()};
  const SideDistance others[] = {{frame.width / 2 - x, -Vec3::UnitX()},
                                 {frame.depth / 2 + y, Vec3::UnitY()},
                                 {frame.depth / 2 - y, -Vec3::UnitY()}};
  for (const SideDistance& d : others)
    if (d.distance < best.distance) best = d;
  return best;
}

/// Whether one of the cube's faces lies within the angle whose cosine is `cos_angle` of the plane with `normal`.
bool aligned(const Quat& orientation, const Vec3& normal, double cos_angle) {
  for (const Vec3& axis : cubeAxes(orientation))
    if (std::abs(axis.dot(normal)) >= cos_angle) return true;
  return false;
}

struct LayerSum {
  std::vector<Quat> orientations;
  int aligned = 0;
};

std::vector<WallOrderLayer> layersOf(const std::vector<LayerSum>& sums, double width) {
  std::vector<WallOrderLayer> out;
  for (std::size_t k = 0; k < sums.size(); ++k) {
    WallOrderLayer layer;
    layer.distance = (static_cast<double>(k) + 0.5) * width;
    layer.cubes = static_cast<int>(sums[k].orientations.size());
    if (layer.cubes > 0) {
      layer.p4 = cubaticOrder(sums[k].orientations);
      layer.aligned = static_cast<double>(sums[k].aligned) / layer.cubes;
    }
    out.push_back(layer);
  }
  return out;
}

}  // namespace

double randomAlignedFraction(double angle) { return 3 * (1 - std::cos(angle)); }

double alignedWithin(const std::vector<WallOrderLayer>& layers, double distance) {
  double aligned = 0;
  int cubes = 0;
  for (const auto& layer : layers) {
    if (layer.distance >= distance || layer.cubes == 0) continue;
    aligned += layer.aligned * layer.cubes;
    cubes += layer.cubes;
  }
  return cubes > 0 ? aligned / cubes : kNaN;
}

WallOrderProfile wallOrderProfile(const Snapshot& snapshot, double a, double bed_height,
                                  const WallOrderSettings& settings) {
  WallOrderProfile profile;
  profile.layer_width = settings.layer_width * a;
  profile.alignment_angle = settings.alignment_angle;
  const double width = profile.layer_width;
  if (!(width > 0) || !(bed_height > 0)) return profile;
  const double cos_angle = std::cos(settings.alignment_angle);
  const ContainerFrame frame = containerFrame(snapshot);

  // Out to the middle of the section from the side walls, up to the bed height from the floor.
  const double half_section = frame.cylinder() ? frame.radius : std::min(frame.width, frame.depth) / 2;
  // (A length of a whole number of layers, up to rounding, has that number of layers.)
  auto layerCount = [&](double length) { return static_cast<std::size_t>(std::max(0.0, std::ceil(length / width - 1e-9))); };
  std::vector<LayerSum> side(frame.periodic() ? 0 : layerCount(half_section));
  std::vector<LayerSum> floor(layerCount(bed_height));
  for (int b = 0; b < snapshot.bodyCount(); ++b) {
    if (snapshot.shapes[snapshot.shape[b]].spec.type != ShapeSpec::Type::Cube) continue;
    const Vec3 p = frame.wrap(snapshot.position[b]);
    const Quat& q = snapshot.orientation[b];
    const double height = p.z() - frame.floor;
    if (height < 0 || height >= bed_height) continue;
    const auto floor_layer = static_cast<std::size_t>(height / width);
    if (floor_layer < floor.size()) {
      floor[floor_layer].orientations.push_back(q);
      floor[floor_layer].aligned += aligned(q, Vec3::UnitZ(), cos_angle);
    }
    if (side.empty()) continue;
    const SideDistance d = sideDistance(frame, p);
    if (d.distance < 0) continue;
    const auto side_layer = static_cast<std::size_t>(d.distance / width);
    if (side_layer < side.size()) {
      side[side_layer].orientations.push_back(q);
      side[side_layer].aligned += aligned(q, d.normal, cos_angle);
    }
  }
  profile.side = layersOf(side, width);
  profile.floor = layersOf(floor, width);
  return profile;
}

}  // namespace cubepack::analysis
