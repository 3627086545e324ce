#include "cubepack/shape.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <deque>
#include <mutex>
#include <stdexcept>

namespace cubepack {

int ShapeTemplate::surfaceCount() const { return static_cast<int>(std::count(surface.begin(), surface.end(), true)); }

double defaultSphereRadius(const ShapeSpec& spec) {
  return std::min(spec.sides.maxCoeff() / (spec.spheres_per_edge + 2), spec.sides.minCoeff() / 4);
}

namespace {

// An n_x x n_y x n_z lattice of spheres of radius r whose envelope just fits the box `sides`: centres spaced
// (side - 2r)/(n - 1) along each axis, the count along the longest edge given, the others chosen so the spacing
// is as close to it as the sides allow. Only lattice sites on the boundary can touch anything.
void layoutLattice(const ShapeSpec& spec, std::vector<Vec3>& centres, std::vector<double>& radii,
                   std::vector<bool>& surface) {
  const double r = spec.sphere_radius > 0 ? spec.sphere_radius : defaultSphereRadius(spec);
  const int n_long = spec.spheres_per_edge;
  if (n_long < 2) throw std::invalid_argument("spheres_per_edge must be >= 2");
  if (r <= 0 || 2 * r > spec.sides.minCoeff() * (1 + 1e-12))
    throw std::invalid_argument("sphere_radius must lie in (0, side/2]");
  const double spacing = (spec.sides.maxCoeff() - 2 * r) / (n_long - 1);
  int n[3];
  double s[3];
  for (int k = 0; k < 3; ++k) {
    const double span = spec.sides[k] - 2 * r;
    n[k] = (span <= 1e-12 * spec.sides[k] || spacing <= 0) ? 1 : std::max(2, int(std::lround(span / spacing)) + 1);
    s[k] = n[k] > 1 ? span / (n[k] - 1) : 0;
  }
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) {
        centres.emplace_back(-0.5 * (spec.sides[0] - 2 * r) + i * s[0], -0.5 * (spec.sides[1] - 2 * r) + j * s[1],
                             -0.5 * (spec.sides[2] - 2 * r) + k * s[2]);
        radii.push_back(r);
        surface.push_back(i == 0 || j == 0 || k == 0 || i == n[0] - 1 || j == n[1] - 1 || k == n[2] - 1);
      }
}

// A sphere is interior when its whole surface lies inside the other spheres (tested on 2000 points spread
// evenly over it), so nothing outside the body can reach it without first overlapping the others.
void markCoveredSpheres(const std::vector<Vec3>& centres, const std::vector<double>& radii,
                        std::vector<bool>& surface) {
  const int samples = 2000;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (std::size_t a = 0; a < centres.size(); ++a) {
    bool covered = true;
    for (int s = 0; s < samples && covered; ++s) {
      const double z = 1.0 - 2.0 * (s + 0.5) / samples;
      const double rho = std::sqrt(1.0 - z * z);
      const Vec3 p = centres[a] + radii[a] * Vec3(rho * std::cos(golden * s), rho * std::sin(golden * s), z);
      covered = false;
      for (std::size_t b = 0; b < centres.size() && !covered; ++b)
        covered = b != a && (p - centres[b]).norm() < radii[b] * (1 - 1e-9);
    }
    surface[a] = !covered;
  }
}

// Moments of the union along the z-line through (x, y): the merged intervals integrated exactly.
struct LineMoments {
  double m0 = 0, m1 = 0, m2 = 0;  // integrals of 1, z, z^2 over the part of the line inside the union
};

LineMoments lineMoments(double x, double y, const std::vector<Vec3>& centres, const std::vector<double>& radii,
                        std::vector<std::pair<double, double>>& intervals) {
  intervals.clear();
  for (std::size_t k = 0; k < centres.size(); ++k) {
    const double dx = x - centres[k].x(), dy = y - centres[k].y();
    const double h2 = radii[k] * radii[k] - dx * dx - dy * dy;
    if (h2 > 0) {
      const double h = std::sqrt(h2);
      intervals.emplace_back(centres[k].z() - h, centres[k].z() + h);
    }
  }
  LineMoments m;
  if (intervals.empty()) return m;
  std::sort(intervals.begin(), intervals.end());
  auto add = [&m](double lo, double hi) {
    m.m0 += hi - lo;
    m.m1 += 0.5 * (hi * hi - lo * lo);
    m.m2 += (hi * hi * hi - lo * lo * lo) / 3.0;
  };
  double lo = intervals[0].first, hi = intervals[0].second;
  for (std::size_t i = 1; i < intervals.size(); ++i) {
    if (intervals[i].first > hi) {
      add(lo, hi);
      lo = intervals[i].first;
    }
    hi = std::max(hi, intervals[i].second);
  }
  add(lo, hi);
  return m;
}

// Volume, first and second moments of the union on one grid.
struct Moments {
  double volume = 0;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();  // integral of r r^T
};

Moments unionMoments(const std::vector<Vec3>& centres, const std::vector<double>& radii, int resolution) {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (std::size_t k = 0; k < centres.size(); ++k) {
    lo = lo.cwiseMin(centres[k] - Vec3::Constant(radii[k]));
    hi = hi.cwiseMax(centres[k] + Vec3::Constant(radii[k]));
  }
  const double hx = (hi.x() - lo.x()) / resolution, hy = (hi.y() - lo.y()) / resolution;
  Moments total;
  std::vector<std::pair<double, double>> intervals;
  for (int i = 0; i < resolution; ++i) {
    const double x = lo.x() + (i + 0.5) * hx;
    for (int j = 0; j < resolution; ++j) {
      const double y = lo.y() + (j + 0.5) * hy;
      const LineMoments m = lineMoments(x, y, centres, radii, intervals);
      if (m.m0 == 0) continue;
      const double w = hx * hy;
      total.volume += w * m.m0;
      total.first += w * Vec3(x * m.m0, y * m.m0, m.m1);
      Mat3 s;
      s << x * x * m.m0, x * y * m.m0, x * m.m1,  //
          x * y * m.m0, y * y * m.m0, y * m.m1,   //
          x * m.m1, y * m.m1, m.m2;
      total.second += w * s;
    }
  }
  return total;
}

MassProperties fromMoments(const Moments& m) {
  MassProperties p;
  p.volume = m.volume;
  p.centre = m.first / m.volume;
  // Inertia about the centre: integral of (|r|^2 1 - r r^T), shifted by the parallel-axis theorem.
  const Mat3 origin = m.second.trace() * Mat3::Identity() - m.second;
  p.inertia_per_density = origin - m.volume * (p.centre.squaredNorm() * Mat3::Identity() - p.centre * p.centre.transpose());
  return p;
}

MassProperties solidMassProperties(const ShapeSpec& spec) {
  MassProperties p;
  if (spec.type == ShapeSpec::Type::Sphere) {
    p.volume = 4.0 / 3.0 * kPi * std::pow(spec.radius, 3);
    p.inertia_per_density = Mat3::Identity() * (0.4 * p.volume * spec.radius * spec.radius);
  } else if (spec.type == ShapeSpec::Type::Cube || spec.type == ShapeSpec::Type::Cuboid) {
    const Vec3& s = spec.sides;
    p.volume = s.prod();
    p.inertia_per_density = Vec3(s.y() * s.y() + s.z() * s.z(), s.x() * s.x() + s.z() * s.z(),
                                 s.x() * s.x() + s.y() * s.y()).asDiagonal();
    p.inertia_per_density *= p.volume / 12.0;
  } else {
    throw std::invalid_argument("mass_model solid needs a sphere, cube or cuboid shape");
  }
  return p;
}

// A lattice of equal spheres has the mirror symmetries of its box: its centre is the box's, its inertia tensor
// is diagonal, and the moments about axes whose sides are equal are equal. The grid integral keeps these only
// to within its error (the three moments of a union cube differ by 1e-6 to 5e-5 of themselves), which would
// make every cube a slightly asymmetric top, turned by the general rotor split with its five sub-rotations
// each step instead of one exact turn about omega. The symmetric values lie within that error.
void imposeBoxSymmetry(const Vec3& sides, MassProperties& mp) {
  mp.centre.setZero();
  const Vec3 moments = mp.inertia_per_density.diagonal();
  Vec3 symmetric;
  for (int k = 0; k < 3; ++k) {
    double sum = 0;
    int equal = 0;
    for (int l = 0; l < 3; ++l)
      if (sides[l] == sides[k]) {
        sum += moments[l];
        ++equal;
      }
    symmetric[k] = sum / equal;
  }
  mp.inertia_per_density = symmetric.asDiagonal();
}

}  // namespace

void layoutSpheres(const ShapeSpec& spec, std::vector<Vec3>& centres, std::vector<double>& radii,
                   std::vector<bool>& surface) {
  centres.clear();
  radii.clear();
  surface.clear();
  switch (spec.type) {
    case ShapeSpec::Type::Sphere:
      if (!(spec.radius > 0)) throw std::invalid_argument("radius must be > 0");
      centres.push_back(Vec3::Zero());
      radii.push_back(spec.radius);
      surface.push_back(true);
      break;
    case ShapeSpec::Type::Cube:
    case ShapeSpec::Type::Cuboid:
      layoutLattice(spec, centres, radii, surface);
      break;
    case ShapeSpec::Type::Spheres:
      if (spec.centres.empty() || spec.centres.size() != spec.radii.size())
        throw std::invalid_argument("spheres: expected a non-empty list of [x, y, z, r]");
      centres = spec.centres;
      radii = spec.radii;
      surface.assign(centres.size(), true);
      markCoveredSpheres(centres, radii, surface);
      break;
  }
}

MassProperties unionMassProperties(const std::vector<Vec3>& centres, const std::vector<double>& radii,
                                   int resolution) {
  // The integral costs some 0.1 s for a 64-sphere cube, and a study (or a server) fills the same shape for each
  // of its jobs: the results for the last few shapes asked for are kept, per process. The integral depends on
  // the arguments alone, so a kept result is the one it would compute.
  struct Kept {
    std::vector<Vec3> centres;
    std::vector<double> radii;
    int resolution;
    MassProperties result;
  };
  static std::mutex mutex;
  static std::deque<Kept> kept;
  {
    std::lock_guard lock(mutex);
    for (const Kept& k : kept)
      if (k.resolution == resolution && k.radii == radii && k.centres == centres) return k.result;
  }
  MassProperties fine = fromMoments(unionMoments(centres, radii, resolution));
  const MassProperties coarse = fromMoments(unionMoments(centres, radii, std::max(2, resolution / 2)));
  // The midpoint rule converges at least linearly in the grid spacing, so the change from half the
  // resolution bounds the error of the finer result.
  fine.volume_error = std::abs(fine.volume - coarse.volume);
  fine.inertia_error = (fine.inertia_per_density - coarse.inertia_per_density).cwiseAbs().maxCoeff();
  std::lock_guard lock(mutex);
  kept.push_back({centres, radii, resolution, fine});
  if (kept.size() > 8) kept.pop_front();
  return fine;
}

ShapeTemplate makeTemplate(const ShapeSpec& spec, double density, MassModel model, int resolution) {
  if (!(density > 0)) throw std::invalid_argument("density must be > 0");
  ShapeTemplate t;
  t.spec = spec;
  std::vector<Vec3> centres;
  layoutSpheres(spec, centres, t.radii, t.surface);
  t.mass_properties = model == MassModel::Solid ? solidMassProperties(spec) : unionMassProperties(centres, t.radii, resolution);
  if (model == MassModel::Union && (spec.type == ShapeSpec::Type::Cube || spec.type == ShapeSpec::Type::Cuboid))
    imposeBoxSymmetry(spec.sides, t.mass_properties);
  const MassProperties& mp = t.mass_properties;
  t.mass = density * mp.volume;
  t.shape_centre = mp.centre;

  // Principal frame. A tensor that is already diagonal (every cube, and any shape built along its axes)
  // keeps the shape's own axes, so that degenerate moments do not pick arbitrary axes.
  const Mat3 I = mp.inertia_per_density;
  const double off = std::max({std::abs(I(0, 1)), std::abs(I(0, 2)), std::abs(I(1, 2))});
  Mat3 axes = Mat3::Identity();  // columns: principal axes in the shape frame
  Vec3 moments = I.diagonal();
  if (off > 1e-9 * I.trace()) {
    Eigen::SelfAdjointEigenSolver<Mat3> solver(I);
    axes = solver.eigenvectors();
    if (axes.determinant() < 0) axes.col(2) *= -1;
    moments = solver.eigenvalues();
  }
  t.inertia = density * moments;
  t.shape_to_principal = Quat(Mat3(axes.transpose())).normalized();
  t.min_radius = 1e300;
  for (std::size_t k = 0; k < centres.size(); ++k) {
    t.centres.push_back(t.shape_to_principal * (centres[k] - t.shape_centre));
    t.bounding_radius = std::max(t.bounding_radius, t.centres.back().norm() + t.radii[k]);
    t.min_radius = std::min(t.min_radius, t.radii[k]);
  }
  return t;
}

}  // namespace cubepack
