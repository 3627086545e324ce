#include "cubepack/damping_from_restitution.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cubepack {

namespace {

// Scaled normal force of the delta^(1/4) dashpot model: x'' = f(x, x').
double scaledForce(double x, double v, double alpha) {
  if (x <= 0) return 0;
  return -x * std::sqrt(x) - alpha * std::sqrt(std::sqrt(x)) * v;
}

}  // namespace

double restitutionFromDamping(double c_n) {
  if (c_n < 0) throw std::invalid_argument("damping coefficient must be >= 0");
  if (c_n == 0) return 1.0;
  const double alpha = 3.0 * c_n;
  // RK4 on the scaled equation from first touch (x = 0, v = 1). The undamped contact lasts 3.2 time units;
  // 2e-4 per step resolves the force and the crossing to better than 1e-6.
  const double h = 2e-4;
  double x = 0, v = 1;
  for (int i = 0; i < 1000000; ++i) {
    auto f = [&](double xx, double vv) { return scaledForce(xx, vv, alpha); };
    const double k1x = v, k1v = f(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = f(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = f(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = f(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    // The contact ends when the total force would pull (it is clipped to zero) or the overlap vanishes;
    // interpolate the speed at that instant.
    const double fn = scaledForce(xn, vn, alpha);
    if (vn < 0 && (xn <= 0 || fn >= 0)) {
      const double f0 = scaledForce(x, v, alpha);
      double w = 1.0;
      if (xn <= 0)
        w = x / (x - xn);
      else if (fn != f0)
        w = -f0 / (fn - f0);
      w = std::clamp(w, 0.0, 1.0);
      return -(v + w * (vn - v));
    }
    x = xn;
    v = vn;
  }
  return 0.0;
}

double dampingFromRestitution(double e) {
  if (!(e > 0 && e <= 1)) throw std::invalid_argument("restitution must lie in (0, 1]");
  if (e == 1) return 0.0;
  double lo = 0, hi = 1;
  while (restitutionFromDamping(hi) > e) hi *= 2;
  for (int i = 0; i < 60 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (restitutionFromDamping(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace cubepack
