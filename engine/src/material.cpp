#include "cubepack/material.hpp"

#include "cubepack/damping_from_restitution.hpp"

namespace cubepack {

namespace {
double shearModulus(const Material& m) { return m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio)); }
}  // namespace

PairParameters pairParameters(const Material& first, const Material& second) {
  PairParameters p;
  const double s1 = first.poisson_ratio, s2 = second.poisson_ratio;
  p.E_star = 1.0 / ((1 - s1 * s1) / first.youngs_modulus + (1 - s2 * s2) / second.youngs_modulus);
  p.G_star = 1.0 / ((2 - s1) / shearModulus(first) + (2 - s2) / shearModulus(second));
  p.mu_s = second.sliding_friction;
  p.mu_r = second.rolling_friction;
  p.c_n = second.restitution ? dampingFromRestitution(*second.restitution) : second.damping_normal;
  p.c_t = second.damping_tangential;
  p.damping_per_pair = second.damping_scope == DampingScope::Pair;
  return p;
}

}  // namespace cubepack
