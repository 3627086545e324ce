#include "cubepack/random_insertion.hpp"

#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace cubepack {

Quat uniformRandomRotation(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double u1 = u(rng), u2 = u(rng), u3 = u(rng);
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  return Quat(a * std::sin(2 * kPi * u2), a * std::cos(2 * kPi * u2), b * std::sin(2 * kPi * u3),
              b * std::cos(2 * kPi * u3)).normalized();
}

namespace {

// The solid a body is tested as: an oriented box of half-sides `half` (cube, cuboid) or a sphere.
struct Solid {
  Vec3 centre;
  Mat3 axes;  // columns: the box's axes in the world
  Vec3 half;
  bool box = false;
  double radius = 0;  // bounding radius
};

// Separating-axis test of two oriented boxes (15 axes).
bool boxesOverlap(const Solid& a, const Solid& b) {
  const Mat3 R = a.axes.transpose() * b.axes;
  const Mat3 absR = R.cwiseAbs().array() + 1e-12;
  const Vec3 t = a.axes.transpose() * (b.centre - a.centre);
  for (int i = 0; i < 3; ++i)
    if (std::abs(t[i]) > a.half[i] + absR.row(i).dot(b.half)) return false;
  for (int j = 0; j < 3; ++j)
    if (std::abs(t.dot(R.col(j))) > absR.col(j).dot(a.half) + b.half[j]) return false;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = a.half[i1] * absR(i2, j) + a.half[i2] * absR(i1, j);
      const double rb = b.half[j1] * absR(i, j2) + b.half[j2] * absR(i, j1);
      if (std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j)) > ra + rb) return false;
    }
  return true;
}

bool overlap(const Solid& a, const Solid& b) {
  if ((a.centre - b.centre).norm() >= a.radius + b.radius) return false;
  return a.box && b.box ? boxesOverlap(a, b) : true;
}

// The solid a shape is tested as, in its own frame: half-sides of its box, or its bounding sphere.
struct SolidModel {
  bool box = false;
  Vec3 half;
  double radius = 0;  // bounding radius
  double volume = 0;
};

SolidModel solidModel(const ShapeTemplate& shape) {
  SolidModel s;
  s.box = shape.spec.type == ShapeSpec::Type::Cube || shape.spec.type == ShapeSpec::Type::Cuboid;
  s.half = s.box ? Vec3(0.5 * shape.spec.sides) : Vec3::Constant(shape.bounding_radius);
  s.radius = s.box ? s.half.norm() : shape.bounding_radius;
  s.volume = s.box ? shape.spec.sides.prod() : 4.0 / 3.0 * kPi * std::pow(s.radius, 3);
  return s;
}

double slabHeight(const SolidModel& solid, const InsertionRegion& region) {
  return region.slab_height > 0 ? region.slab_height : 2 * solid.radius;
}

int slabCapacity(const SolidModel& solid, const InsertionRegion& region) {
  const Vec3 size = region.hi - region.lo;
  const double section = region.cylinder_radius > 0 ? kPi * region.cylinder_radius * region.cylinder_radius
                                                    : size.x() * size.y();
  return std::max(1, int(region.fill_fraction * section * slabHeight(solid, region) / solid.volume));
}

}  // namespace

int slabCapacity(const ShapeTemplate& shape, const InsertionRegion& region) {
  return slabCapacity(solidModel(shape), region);
}

VerticalExtent verticalExtent(const ShapeTemplate& shape, const Vec3& position, const Quat& orientation) {
  const SolidModel solid = solidModel(shape);
  // A box is placed by its geometric centre, other shapes by their bounding sphere about the centre of mass.
  if (!solid.box) return {position.z() - solid.radius, position.z() + solid.radius};
  const Vec3 centre = position - orientation * shape.shape_centre;
  const double extent = orientation.toRotationMatrix().row(2).cwiseAbs().dot(solid.half);
  return {centre.z() - extent, centre.z() + extent};
}

std::vector<BodyInit> randomInsertion(const ShapeTemplate& shape, int shape_id, int count,
                                      const InsertionRegion& region, std::mt19937_64& rng) {
  const SolidModel solid = solidModel(shape);
  const bool box = solid.box;
  const Vec3 half = solid.half;
  const double radius = solid.radius;
  const Vec3 size = region.hi - region.lo;
  if (size.x() < 2 * half.minCoeff() || size.y() < 2 * half.minCoeff())
    throw std::invalid_argument("insertion region narrower than a particle");

  // Bodies go in slab by slab, each slab one bounding diameter tall unless the region says otherwise; accepted
  // bodies are kept in a hash grid of bounding-diameter cells, so each trial looks at a few neighbours only.
  const double slab = slabHeight(solid, region);
  const bool round = region.cylinder_radius > 0;
  const Vec3 axis_centre = 0.5 * (region.lo + region.hi);
  const int per_slab = slabCapacity(solid, region);
  const double cell = 2 * radius;
  std::unordered_map<long long, std::vector<int>> grid;
  auto key = [&](long long i, long long j, long long k) { return (k * 4096 + j) * 4096 + i; };
  auto cellOf = [&](const Vec3& p, int d) { return static_cast<long long>(std::floor((p[d] - region.lo[d]) / cell)); };

  std::vector<Solid> placed;
  std::vector<BodyInit> bodies;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double slab_bottom = region.lo.z();
  while (static_cast<int>(bodies.size()) < count) {
    int in_slab = 0;
    for (int trial = 0; trial < 50 * per_slab && in_slab < per_slab && static_cast<int>(bodies.size()) < count; ++trial) {
      Solid s;
      const Quat q = uniformRandomRotation(rng);
      s.axes = q.toRotationMatrix();
      s.half = half;
      s.box = box;
      s.radius = radius;
      // World half-extent of the solid, so that it lies wholly inside the region.
      const Vec3 extent = box ? Vec3(s.axes.cwiseAbs() * half) : Vec3::Constant(radius);
      Vec3 lo = region.lo + extent, hi = region.hi - extent;
      lo.z() = std::max(slab_bottom, region.lo.z() + extent.z());
      hi.z() = lo.z() + slab;
      if (lo.x() > hi.x() || lo.y() > hi.y()) continue;
      s.centre = Vec3(lo.x() + u(rng) * (hi.x() - lo.x()), lo.y() + u(rng) * (hi.y() - lo.y()),
                      lo.z() + u(rng) * (hi.z() - lo.z()));
      if (round && std::hypot(s.centre.x() - axis_centre.x(), s.centre.y() - axis_centre.y()) +
                           std::hypot(extent.x(), extent.y()) > region.cylinder_radius)
        continue;
      const long long ci = cellOf(s.centre, 0), cj = cellOf(s.centre, 1), ck = cellOf(s.centre, 2);
      bool free = true;
      for (long long k = ck - 1; k <= ck + 1 && free; ++k)
        for (long long j = cj - 1; j <= cj + 1 && free; ++j)
          for (long long i = ci - 1; i <= ci + 1 && free; ++i) {
            auto it = grid.find(key(i, j, k));
            if (it == grid.end()) continue;
            for (int other : it->second)
              if (overlap(s, placed[other])) {
                free = false;
                break;
              }
          }
      if (!free) continue;
      grid[key(ci, cj, ck)].push_back(static_cast<int>(placed.size()));
      placed.push_back(s);
      BodyInit b;
      b.shape = shape_id;
      // A box is placed by its geometric centre, other shapes by their bounding sphere about the centre of mass.
      b.orientation = q;
      b.position = box ? Vec3(s.centre + q * shape.shape_centre) : s.centre;
      bodies.push_back(b);
      ++in_slab;
    }
    slab_bottom += slab;
  }
  return bodies;
}

}  // namespace cubepack
