// "time_step": "auto" (docs/physics.md §3).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cubepack/simulation.hpp"

namespace cubepack {

namespace {

// Rayleigh time of an element sphere: the period of the surface wave that carries a contact's force away.
double rayleighTime(double radius, const Material& m) {
  const double G = m.youngs_modulus / (2 * (1 + m.poisson_ratio));
  return kPi * radius * std::sqrt(m.density / G) / (0.1631 * m.poisson_ratio + 0.8766);
}

// Duration of an elastic Hertz impact at speed v: 2.9432 delta_max / v.
double hertzTime(double m_bar, double R_bar, double E_star, double v) {
  const double delta_max = std::pow(15.0 * m_bar * v * v / (16.0 * E_star * std::sqrt(R_bar)), 0.4);
  return 2.9432 * delta_max / v;
}

}  // namespace

double autoTimeStep(const std::vector<ShapeTemplate>& shapes, const Material& material, const Material& wall_material,
                    double max_speed) {
  if (shapes.empty()) throw std::invalid_argument("autoTimeStep needs at least one shape");
  const double v = std::max(max_speed, 1e-3);
  const PairParameters pp = pairParameters(material, material), pw = pairParameters(material, wall_material);
  double dt = 1e300;
  for (const ShapeTemplate& t : shapes) {
    // The lightest way the body can meet a contact: its mass, or its rotational inertia seen at the farthest
    // element sphere.
    double reach = 0;
    for (const Vec3& c : t.centres) reach = std::max(reach, c.norm());
    const double m_eff = reach > 0 ? std::min(t.mass, t.inertia.minCoeff() / (reach * reach)) : t.mass;
    dt = std::min(dt, 0.2 * rayleighTime(t.min_radius, material));
    dt = std::min(dt, hertzTime(0.5 * m_eff, 0.5 * t.min_radius, pp.E_star, v) / 50.0);
    dt = std::min(dt, hertzTime(m_eff, t.min_radius, pw.E_star, v) / 50.0);
  }
  return dt;
}

}  // namespace cubepack
