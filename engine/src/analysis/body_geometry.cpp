#include "cubepack/analysis/body_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cubepack/analysis/container_frame.hpp"

namespace cubepack::analysis {

namespace {

// The hull of equal spheres is their centres' convex hull grown by the radius. When the centres' bounding box
// (in the shape frame) has a sphere at each of its corners, that convex hull is the box itself, and the hull a
// box with rounded edges and corners, whose volume is exact: box + slabs on the faces + quarter cylinders
// along the edges + the corner ball.
void setRoundedBoxHull(ShapeGeometry& g) {
  g.hull_volume = std::numeric_limits<double>::quiet_NaN();
  if (g.sphere_centres.empty()) return;
  const double r = g.sphere_radii.front();
  Vec3 lo = g.sphere_centres.front(), hi = lo;
  for (std::size_t k = 0; k < g.sphere_centres.size(); ++k) {
    if (std::abs(g.sphere_radii[k] - r) > 1e-12 * r) return;
    lo = lo.cwiseMin(g.sphere_centres[k]);
    hi = hi.cwiseMax(g.sphere_centres[k]);
  }
  const double tolerance = 1e-9 * std::max(r, (hi - lo).maxCoeff());
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 c((corner & 1) ? hi.x() : lo.x(), (corner & 2) ? hi.y() : lo.y(), (corner & 4) ? hi.z() : lo.z());
    const bool present = std::any_of(g.sphere_centres.begin(), g.sphere_centres.end(),
                                     [&](const Vec3& x) { return (x - c).cwiseAbs().maxCoeff() <= tolerance; });
    if (!present) return;
  }
  const Vec3 e = hi - lo;
  g.hull_centre = 0.5 * (lo + hi);
  g.hull_core_half = 0.5 * e;
  g.hull_radius = r;
  g.hull_volume = e.prod() + 2 * r * (e.x() * e.y() + e.y() * e.z() + e.z() * e.x()) + kPi * r * r * e.sum() +
                  4.0 / 3.0 * kPi * r * r * r;
}

}  // namespace

ShapeGeometry shapeGeometry(const ShapeTemplate& shape) {
  ShapeGeometry g;
  // Template centres are in the principal frame about the centre of mass; the shape frame differs from it by
  // shape_to_principal, and its origin (the solid's centre) sits at -shape_centre from the centre of mass.
  for (std::size_t k = 0; k < shape.centres.size(); ++k) {
    g.sphere_centres.push_back(shape.shape_to_principal.conjugate() * shape.centres[k]);
    g.sphere_radii.push_back(shape.radii[k]);
    g.reach = std::max(g.reach, g.sphere_centres.back().norm() + shape.radii[k]);
  }
  g.solid_centre = -shape.shape_centre;
  switch (shape.spec.type) {
    case ShapeSpec::Type::Cube:
    case ShapeSpec::Type::Cuboid:
      g.kind = ShapeGeometry::Kind::Box;
      g.half_sides = 0.5 * shape.spec.sides;
      g.volume = shape.spec.sides.prod();
      g.reach = std::max(g.reach, g.solid_centre.norm() + g.half_sides.norm());
      g.length = shape.spec.type == ShapeSpec::Type::Cube ? shape.spec.sides.x() : shape.spec.sides.norm();
      break;
    case ShapeSpec::Type::Sphere:
      g.kind = ShapeGeometry::Kind::Ball;
      g.ball_radius = shape.spec.radius;
      g.volume = 4.0 / 3.0 * kPi * std::pow(shape.spec.radius, 3);
      g.reach = std::max(g.reach, g.solid_centre.norm() + g.ball_radius);
      g.length = 2 * shape.spec.radius;
      break;
    case ShapeSpec::Type::Spheres:
      g.kind = ShapeGeometry::Kind::Cluster;
      g.volume = shape.mass_properties.volume;
      g.length = 2 * g.reach;
      break;
  }
  setRoundedBoxHull(g);
  return g;
}

std::vector<ShapeGeometry> shapeGeometries(const Snapshot& snapshot) {
  std::vector<ShapeGeometry> g;
  for (const ShapeTemplate& t : snapshot.shapes) g.push_back(shapeGeometry(t));
  return g;
}

double lengthScale(const Snapshot& snapshot) {
  std::vector<bool> used(snapshot.shapes.size(), false);
  for (int s : snapshot.shape) used.at(s) = true;
  double a = 0;
  for (std::size_t s = 0; s < used.size(); ++s)
    if (used[s]) a = std::max(a, shapeGeometry(snapshot.shapes[s]).length);
  return a;
}

bool PlacedBody::insideHull(const Vec3& p) const {
  if (!std::isfinite(shape->hull_volume)) return false;
  const Vec3 local = rotation.transpose() * (p - centre) - shape->hull_centre;
  const Vec3 outside = (local.cwiseAbs() - shape->hull_core_half).cwiseMax(0.0);
  return outside.squaredNorm() <= shape->hull_radius * shape->hull_radius;
}

bool PlacedBody::insideSphereUnion(const Vec3& p) const {
  const Vec3 local = rotation.transpose() * (p - centre);
  const std::vector<Vec3>& c = shape->sphere_centres;
  const std::vector<double>& r = shape->sphere_radii;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const Vec3 d = local - c[k];
    if (std::abs(d.x()) > r[k] || std::abs(d.y()) > r[k] || std::abs(d.z()) > r[k]) continue;
    if (d.squaredNorm() <= r[k] * r[k]) return true;
  }
  return false;
}

bool PlacedBody::insideSolid(const Vec3& p) const {
  switch (shape->kind) {
    case ShapeGeometry::Kind::Box: {
      const Vec3 local = rotation.transpose() * (p - centre) - shape->solid_centre;
      return (local.cwiseAbs() - shape->half_sides).maxCoeff() <= 0;
    }
    case ShapeGeometry::Kind::Ball:
      return (p - centre - rotation * shape->solid_centre).squaredNorm() <= shape->ball_radius * shape->ball_radius;
    case ShapeGeometry::Kind::Cluster:
      return insideSphereUnion(p);
  }
  return false;
}

namespace {

// Highest height t at which the vertical line (x, y, t) lies in a sphere; -infinity if it misses.
double sphereTop(const Vec3& c, double r, double x, double y) {
  const double h2 = r * r - (x - c.x()) * (x - c.x()) - (y - c.y()) * (y - c.y());
  return h2 >= 0 ? c.z() + std::sqrt(h2) : -std::numeric_limits<double>::infinity();
}

}  // namespace

double PlacedBody::topOnVerticalLine(double x, double y) const {
  constexpr double kMiss = -std::numeric_limits<double>::infinity();
  switch (shape->kind) {
    case ShapeGeometry::Kind::Box: {
      // The line o + t d in the box frame (d = world z there, t = world height): intersect the three slabs.
      const Vec3 o = rotation.transpose() * (Vec3(x, y, 0) - centre) - shape->solid_centre;
      const Vec3 d = rotation.row(2).transpose();
      double t_lo = -std::numeric_limits<double>::infinity(), t_hi = std::numeric_limits<double>::infinity();
      for (int k = 0; k < 3; ++k) {
        const double h = shape->half_sides[k];
        if (std::abs(d[k]) < 1e-300) {
          if (std::abs(o[k]) > h) return kMiss;
          continue;
        }
        double t0 = (-h - o[k]) / d[k], t1 = (h - o[k]) / d[k];
        if (t0 > t1) std::swap(t0, t1);
        t_lo = std::max(t_lo, t0);
        t_hi = std::min(t_hi, t1);
      }
      return t_lo <= t_hi ? t_hi : kMiss;
    }
    case ShapeGeometry::Kind::Ball:
      return sphereTop(centre + rotation * shape->solid_centre, shape->ball_radius, x, y);
    case ShapeGeometry::Kind::Cluster: {
      double top = kMiss;
      for (std::size_t k = 0; k < shape->sphere_centres.size(); ++k)
        top = std::max(top, sphereTop(centre + rotation * shape->sphere_centres[k], shape->sphere_radii[k], x, y));
      return top;
    }
  }
  return kMiss;
}

std::vector<PlacedBody> placeBodies(const Snapshot& snapshot, const std::vector<ShapeGeometry>& shapes,
                                    const Vec3& lo, const Vec3& hi) {
  const ContainerFrame frame = containerFrame(snapshot);
  std::vector<PlacedBody> placed;
  for (int b = 0; b < snapshot.bodyCount(); ++b) {
    const ShapeGeometry& g = shapes.at(snapshot.shape[b]);
    const Vec3& x = snapshot.position[b];
    if (x.z() + g.reach < lo.z() || x.z() - g.reach > hi.z()) continue;
    const Mat3 R = snapshot.orientation[b].normalized().toRotationMatrix();
    for (const Vec3& s : frame.imageShifts(x, g.reach)) {
      const Vec3 c = x + s;
      if (c.x() + g.reach < lo.x() || c.x() - g.reach > hi.x() || c.y() + g.reach < lo.y() || c.y() - g.reach > hi.y())
        continue;
      placed.push_back(PlacedBody{b, &g, c, R});
    }
  }
  return placed;
}

}  // namespace cubepack::analysis
