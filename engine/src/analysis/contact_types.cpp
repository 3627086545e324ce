#include "cubepack/analysis/contact_types.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace cubepack::analysis {

const char* contactTypeName(ContactType type) {
  switch (type) {
    case ContactType::FaceFace: return "face-face";
    case ContactType::EdgeFace: return "edge-face";
    case ContactType::VertexFace: return "vertex-face";
    case ContactType::EdgeEdge: return "edge-edge";
    case ContactType::Other: return "other";
  }
  return "other";
}

CubeFeature cubeFeature(const Vec3& normal, const ContactTypeSettings& settings) {
  Vec3 c = normal.normalized().cwiseAbs();
  std::sort(c.data(), c.data() + 3, std::greater<>());  // c0 >= c1 >= c2
  const double deg = kPi / 180;
  // Angle to the nearest face normal is acos(c0); to the nearest plane normal to an edge (the great circle
  // through two face normals, where an edge's rounded surface points) asin(c2).
  if (std::acos(std::min(1.0, c[0])) <= settings.face_angle * deg) return CubeFeature::Face;
  if (std::asin(std::min(1.0, c[2])) <= settings.edge_angle * deg) return CubeFeature::Edge;
  return CubeFeature::Vertex;
}

namespace {

bool isBox(const ShapeTemplate& t) {
  return t.spec.type == ShapeSpec::Type::Cube || t.spec.type == ShapeSpec::Type::Cuboid;
}

// Centre spacing of the element lattice along the longest edge (m).
double elementSpacing(const ShapeTemplate& t) {
  const int n = std::max(2, t.spec.spheres_per_edge);
  return (t.spec.sides.maxCoeff() - 2 * t.min_radius) / (n - 1);
}

// Number of directions (0, 1, 2) in the plane normal to n along which the points spread by more than `length`.
int patchDimension(const std::vector<Vec3>& points, const Vec3& n, double length) {
  if (points.size() < 2) return 0;
  const Vec3 t1 = n.unitOrthogonal(), t2 = n.cross(t1);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> p;
  for (const Vec3& x : points) p.emplace_back(x.dot(t1), x.dot(t2));
  for (const auto& x : p) mean += x;
  mean /= static_cast<double>(p.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& x : p) cov += (x - mean) * (x - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(cov);
  int dimension = 0;
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector2d e = solver.eigenvectors().col(k);
    double lo = 1e300, hi = -1e300;
    for (const auto& x : p) {
      lo = std::min(lo, x.dot(e));
      hi = std::max(hi, x.dot(e));
    }
    dimension += hi - lo > length;
  }
  return dimension;
}

ContactType pairType(CubeFeature a, CubeFeature b, int patch) {
  using F = CubeFeature;
  if (a == F::Face && b == F::Face)
    return patch >= 2 ? ContactType::FaceFace : patch == 1 ? ContactType::EdgeFace : ContactType::VertexFace;
  if (a == F::Edge && b == F::Edge) return ContactType::EdgeEdge;
  if (a == F::Face || b == F::Face) return (a == F::Edge || b == F::Edge) ? ContactType::EdgeFace : ContactType::VertexFace;
  return ContactType::Other;
}

}  // namespace

ContactTypes contactTypes(const Snapshot& snapshot, const ContactTypeSettings& settings) {
  ContactTypes result;
  // Element contacts grouped by body pair; std::map keeps the pairs in ascending order.
  std::map<std::pair<int, int>, std::vector<int>> groups;
  for (std::size_t k = 0; k < snapshot.contacts.size(); ++k) {
    const ContactRecord& c = snapshot.contacts[k];
    if (c.body_j < 0 || c.body_j == c.body_i) continue;
    if (!isBox(snapshot.shapes.at(snapshot.shape.at(c.body_i))) || !isBox(snapshot.shapes.at(snapshot.shape.at(c.body_j))))
      continue;
    groups[{std::min(c.body_i, c.body_j), std::max(c.body_i, c.body_j)}].push_back(static_cast<int>(k));
  }
  for (const auto& [bodies, records] : groups) {
    PairContact pair;
    pair.body_a = bodies.first;
    pair.body_b = bodies.second;
    pair.element_contacts = static_cast<int>(records.size());
    Vec3 sum = Vec3::Zero();
    std::vector<Vec3> points;
    for (int k : records) {
      const ContactRecord& c = snapshot.contacts[k];
      sum += c.body_i == pair.body_a ? c.normal : Vec3(-c.normal);
      points.push_back(c.point);
    }
    if (sum.norm() < 1e-12 * records.size()) {
      pair.type = ContactType::Other;
    } else {
      pair.normal = sum.normalized();
      const Mat3 Ra = snapshot.orientation[pair.body_a].normalized().toRotationMatrix();
      const Mat3 Rb = snapshot.orientation[pair.body_b].normalized().toRotationMatrix();
      pair.feature_a = cubeFeature(Ra.transpose() * pair.normal, settings);
      pair.feature_b = cubeFeature(Rb.transpose() * Vec3(-pair.normal), settings);
      const double spacing = std::min(elementSpacing(snapshot.shapes[snapshot.shape[pair.body_a]]),
                                      elementSpacing(snapshot.shapes[snapshot.shape[pair.body_b]]));
      pair.patch_dimension = patchDimension(points, pair.normal, settings.patch_fraction * spacing);
      pair.type = pairType(pair.feature_a, pair.feature_b, pair.patch_dimension);
    }
    ++result.counts[static_cast<int>(pair.type)];
    result.pairs.push_back(pair);
  }
  return result;
}

}  // namespace cubepack::analysis
