#include "cubepack/analysis/ipf_color.hpp"

#include <algorithm>

namespace cubepack::analysis {

Vec3 ipfDirection(const Quat& orientation) {
  // World z in the cube frame; the 48 operations of m-3m are the signed permutations of its components, so
  // absolute values sorted as z >= x >= y pick the one image in the standard triangle.
  Vec3 d = (orientation.normalized().conjugate() * Vec3::UnitZ()).cwiseAbs();
  std::sort(d.data(), d.data() + 3);  // d0 <= d1 <= d2
  return Vec3(d[1], d[0], d[2]).normalized();
}

Vec3 ipfColor(const Quat& orientation) {
  const Vec3 d = ipfDirection(orientation);
  // d = c1 [001] + c2 [101] + c3 [111] with c >= 0 in the triangle: c3 = y, c2 = x - y, c1 = z - x. Each corner
  // gets one primary; the weights are scaled so the largest is 1.
  const Vec3 c(d.z() - d.x(), d.x() - d.y(), d.y());
  const Vec3 w = c.cwiseMax(0.0);
  return w / w.maxCoeff();
}

}  // namespace cubepack::analysis
