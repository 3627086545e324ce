#include "cubepack/analysis/orientation_order.hpp"

#include <limits>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace cubepack::analysis {

std::array<Vec3, 3> cubeAxes(const Quat& orientation) {
  const Mat3 R = orientation.normalized().toRotationMatrix();
  return {R.col(0), R.col(1), R.col(2)};
}

double tiltFromZ(const Quat& orientation) {
  const Mat3 R = orientation.normalized().toRotationMatrix();
  return std::acos(std::min(1.0, R.row(2).cwiseAbs().maxCoeff()));
}

namespace {

// The sums over all axes u of (u.n)^4 and (u.n)^2 are a quartic and a quadratic form in n: their tensors are
// built once, in O(N), after which P4(n) and its gradient cost O(1) whatever N.
struct CubaticForm {
  double m4[3][3][3][3] = {};  // sum of u_a u_b u_c u_d
  Mat3 m2 = Mat3::Zero();      // sum of u u^T
  double cubes = 0;

  // P4(n) for unit n, eq. of docs/physics.md §6: (1/(14N)) sum [35 (u.n)^4 - 30 (u.n)^2 + 3].
  double value(const Vec3& n) const {
    double t4 = 0;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        for (int c = 0; c < 3; ++c)
          for (int d = 0; d < 3; ++d) t4 += m4[a][b][c][d] * n[a] * n[b] * n[c] * n[d];
    const double t2 = n.dot(m2 * n);
    return (35 * t4 - 30 * t2 + 9 * cubes) / (14 * cubes);
  }
  Vec3 gradient(const Vec3& n) const {
    Vec3 g4 = Vec3::Zero();
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        for (int c = 0; c < 3; ++c)
          for (int d = 0; d < 3; ++d) g4[a] += m4[a][b][c][d] * n[b] * n[c] * n[d];
    return (35 * 4 * g4 - 30 * 2 * (m2 * n)) / (14 * cubes);
  }
};

// Steepest ascent on the unit sphere with a backtracking (Armijo) step, from n.
Vec3 ascend(const CubaticForm& form, Vec3 n) {
  double f = form.value(n);
  double step = 1;
  for (int it = 0; it < 200; ++it) {
    Vec3 g = form.gradient(n);
    g -= g.dot(n) * n;
    const double g2 = g.squaredNorm();
    if (g2 < 1e-28) break;
    bool moved = false;
    for (step = std::min(1.0, 4 * step); step > 1e-12; step *= 0.5) {
      const Vec3 trial = (n + step * g).normalized();
      const double ft = form.value(trial);
      if (ft >= f + 1e-4 * step * g2) {
        n = trial;
        f = ft;
        moved = true;
        break;
      }
    }
    if (!moved) break;
  }
  return n;
}

}  // namespace

double cubaticOrder(const std::vector<Quat>& orientations, Vec3* director) {
  if (orientations.empty()) return std::numeric_limits<double>::quiet_NaN();
  CubaticForm form;
  form.cubes = static_cast<double>(orientations.size());
  std::vector<Vec3> starts;
  for (const Quat& q : orientations)
    for (const Vec3& u : cubeAxes(q)) {
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          for (int c = 0; c < 3; ++c)
            for (int d = 0; d < 3; ++d) form.m4[a][b][c][d] += u[a] * u[b] * u[c] * u[d];
      form.m2 += u * u.transpose();
      starts.push_back(u);
    }
  // Starts: every body axis, and 600 directions spread evenly over a hemisphere (P4(n) = P4(-n)), about 5 deg
  // apart; the best 8 are refined by steepest ascent and the highest maximum kept.
  const int spread = 600;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int s = 0; s < spread; ++s) {
    const double z = 1.0 - (s + 0.5) / spread;
    const double rho = std::sqrt(1.0 - z * z);
    starts.emplace_back(rho * std::cos(golden * s), rho * std::sin(golden * s), z);
  }
  std::vector<double> value(starts.size());
  for (std::size_t s = 0; s < starts.size(); ++s) value[s] = form.value(starts[s]);
  std::vector<int> order(starts.size());
  std::iota(order.begin(), order.end(), 0);
  const int refine = std::min<int>(8, static_cast<int>(order.size()));
  std::partial_sort(order.begin(), order.begin() + refine, order.end(),
                    [&](int i, int j) { return value[i] > value[j] || (value[i] == value[j] && i < j); });
  double best = -1e300;
  Vec3 best_n = Vec3::UnitZ();
  for (int r = 0; r < refine; ++r) {
    const Vec3 n = ascend(form, starts[order[r]]);
    const double f = form.value(n);
    if (f > best) {
      best = f;
      best_n = n;
    }
  }
  if (director) *director = best_n;
  return best;
}

double nematicOrder(const std::vector<Quat>& orientations, Vec3* director) {
  if (orientations.empty()) return std::numeric_limits<double>::quiet_NaN();
  Mat3 Q = Mat3::Zero();
  for (const Quat& q : orientations) {
    const Mat3 R = q.normalized().toRotationMatrix();
    int k;
    R.row(2).cwiseAbs().maxCoeff(&k);
    const Vec3 u = R.col(k);
    Q += 1.5 * u * u.transpose() - 0.5 * Mat3::Identity();
  }
  Q /= static_cast<double>(orientations.size());
  Eigen::SelfAdjointEigenSolver<Mat3> solver(Q);
  if (director) *director = solver.eigenvectors().col(2);
  return solver.eigenvalues()(2);
}

OrientationOrder orientationOrder(const Snapshot& snapshot, const std::vector<int>& bodies) {
  OrientationOrder result;
  std::vector<Quat> q;
  for (int b : bodies)
    if (snapshot.shapes.at(snapshot.shape.at(b)).spec.type == ShapeSpec::Type::Cube) {
      result.bodies.push_back(b);
      q.push_back(snapshot.orientation[b]);
      result.tilt.push_back(tiltFromZ(snapshot.orientation[b]));
    }
  if (q.empty()) return result;
  result.mean_tilt = std::accumulate(result.tilt.begin(), result.tilt.end(), 0.0) / q.size();
  result.p4 = cubaticOrder(q, &result.cubatic_director);
  result.s2 = nematicOrder(q, &result.nematic_director);
  return result;
}

}  // namespace cubepack::analysis
