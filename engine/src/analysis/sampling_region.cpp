#include "cubepack/analysis/sampling_region.hpp"

#include <algorithm>
#include <cmath>

#include "cubepack/analysis/container_frame.hpp"

namespace cubepack::analysis {

bool SamplingRegion::empty() const {
  if (!(hi.z() > lo.z())) return true;
  return shape == Shape::Cylinder ? !(radius > 0) : !(hi.x() > lo.x() && hi.y() > lo.y());
}

double SamplingRegion::volume() const {
  if (empty()) return 0;
  const double h = hi.z() - lo.z();
  return shape == Shape::Cylinder ? kPi * radius * radius * h : (hi.x() - lo.x()) * (hi.y() - lo.y()) * h;
}

bool SamplingRegion::contains(const Vec3& p) const {
  if (empty() || p.z() < lo.z() || p.z() > hi.z()) return false;
  if (shape == Shape::Cylinder) {
    const double dx = p.x() - centre_x, dy = p.y() - centre_y;
    return dx * dx + dy * dy <= radius * radius;
  }
  if (periodic) return true;  // the box spans the periodic cell: every x-y position has an image in it
  return p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y();
}

SamplingRegion SamplingRegion::shrunk(double d) const {
  SamplingRegion r = *this;
  r.lo.z() += d;
  r.hi.z() -= d;
  r.bed_margin += d;
  if (shape == Shape::Cylinder) {
    r.radius = std::max(0.0, radius - d);
    r.lo.head<2>() = Eigen::Vector2d(centre_x - r.radius, centre_y - r.radius);
    r.hi.head<2>() = Eigen::Vector2d(centre_x + r.radius, centre_y + r.radius);
  } else if (!periodic) {
    r.lo.head<2>().array() += d;
    r.hi.head<2>().array() -= d;
  }
  return r;
}

SamplingRegion boxRegion(const Vec3& lo, const Vec3& hi) {
  SamplingRegion r;
  r.lo = lo;
  r.hi = hi;
  return r;
}

SamplingRegion cylinderRegion(double centre_x, double centre_y, double radius, double z_lo, double z_hi) {
  SamplingRegion r;
  r.shape = SamplingRegion::Shape::Cylinder;
  r.centre_x = centre_x;
  r.centre_y = centre_y;
  r.radius = radius;
  r.lo = Vec3(centre_x - radius, centre_y - radius, z_lo);
  r.hi = Vec3(centre_x + radius, centre_y + radius, z_hi);
  return r;
}

SamplingRegion samplingRegion(const Snapshot& snapshot, double bed_height, double a,
                              const SamplingRegionSettings& settings) {
  const ContainerFrame frame = containerFrame(snapshot);
  const double z_lo = frame.floor + settings.floor_inset * a;
  const double z_hi = frame.floor + bed_height - settings.top_inset * a;
  // A periodic cell has no side faces: only the floor and the top bound its bed.
  const double margin = std::max(0.0, a * (frame.periodic() ? std::min(settings.floor_inset, settings.top_inset)
                                                            : std::min({settings.floor_inset, settings.top_inset,
                                                                        settings.side_inset})));
  SamplingRegion r;
  if (frame.cylinder()) {
    r = cylinderRegion(frame.centre_x, frame.centre_y, std::max(0.0, frame.radius - settings.side_inset * a), z_lo, z_hi);
  } else {
    const double inset = frame.periodic() ? 0.0 : settings.side_inset * a;
    r = boxRegion(frame.sectionLo() + Vec3(inset, inset, z_lo), frame.sectionHi() + Vec3(-inset, -inset, z_hi));
    r.periodic = frame.periodic();
  }
  r.bed_margin = margin;
  return r;
}

}  // namespace cubepack::analysis
