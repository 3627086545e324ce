#include "cubepack/analysis/container_frame.hpp"

#include <cmath>

namespace cubepack::analysis {

bool ContainerFrame::insideSection(double x, double y) const {
  if (periodic()) return true;
  if (cylinder()) {
    const double dx = x - centre_x, dy = y - centre_y;
    return dx * dx + dy * dy <= radius * radius;
  }
  return std::abs(x - centre_x) <= 0.5 * width && std::abs(y - centre_y) <= 0.5 * depth;
}

double ContainerFrame::area() const { return cylinder() ? kPi * radius * radius : width * depth; }

Vec3 ContainerFrame::sectionLo() const {
  return cylinder() ? Vec3(centre_x - radius, centre_y - radius, 0) : Vec3(centre_x - 0.5 * width, centre_y - 0.5 * depth, 0);
}

Vec3 ContainerFrame::sectionHi() const {
  return cylinder() ? Vec3(centre_x + radius, centre_y + radius, 0) : Vec3(centre_x + 0.5 * width, centre_y + 0.5 * depth, 0);
}

Vec3 ContainerFrame::wrap(const Vec3& p) const {
  if (!periodic()) return p;
  const Vec3 lo = sectionLo();
  Vec3 q = p;
  q.x() -= width * std::floor((p.x() - lo.x()) / width);
  q.y() -= depth * std::floor((p.y() - lo.y()) / depth);
  return q;
}

std::vector<Vec3> ContainerFrame::imageShifts(const Vec3& p, double reach) const {
  if (!periodic()) return {Vec3::Zero()};
  const Vec3 base = wrap(p) - p;
  const Vec3 lo = sectionLo(), hi = sectionHi();
  std::vector<Vec3> shifts;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j) {
      const Vec3 s = base + Vec3(i * width, j * depth, 0);
      const Vec3 q = p + s;
      if (q.x() + reach >= lo.x() && q.x() - reach <= hi.x() && q.y() + reach >= lo.y() && q.y() - reach <= hi.y())
        shifts.push_back(s);
    }
  return shifts;
}

ContainerFrame containerFrame(const Snapshot& snapshot) {
  const ContainerSpec& c = snapshot.container;
  ContainerFrame f;
  f.type = c.type;
  f.floor = c.floor_z + snapshot.container_offset.z();
  f.centre_x = snapshot.container_offset.x();
  f.centre_y = snapshot.container_offset.y();
  f.width = c.width;
  f.depth = c.depth;
  f.radius = 0.5 * c.diameter;
  return f;
}

}  // namespace cubepack::analysis
