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

}  // namespace

std::vector<BodyInit> randomInsertion(const ShapeTemplate& shape, int shape_id, int count,
                                      const InsertionRegion& region, std::mt19937_64& rng) {
  const bool box = shape.spec.type == ShapeSpec::Type::Cube || shape.spec.type == ShapeSpec::Type::Cuboid;
  const Vec3 half = box ? Vec3(0.5 * shape.spec.sides) : Vec3::Constant(shape.bounding_radius);
  const double radius = box ? half.norm() : shape.bounding_radius;
  const double body_volume = box ? shape.spec.sides.prod() : 4.0 / 3.0 * kPi * std::pow(radius, 3);
  const Vec3 size = region.hi - region.lo;
  if (size.x() < 2 * half.minCoeff() || size.y() < 2 * half.minCoeff())
    throw std::invalid_argument("insertion region narrower than a particle");

  // Bodies go in slab by slab, each slab one bounding diameter tall; accepted bodies are kept in a hash grid
  // of bounding-diameter cells, so each trial looks at a few neighbours only.
  const double slab = 2 * radius;
  const bool round = region.cylinder_radius > 0;
  const Vec3 axis_centre = 0.5 * (region.lo + region.hi);
  const double section = round ? kPi * region.cylinder_radius * region.cylinder_radius : size.x() * size.y();
  const int per_slab = std::max(1, int(region.fill_fraction * section * slab / body_volume));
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
