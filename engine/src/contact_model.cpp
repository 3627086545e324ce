#include "cubepack/contact_model.hpp"

#include <algorithm>
#include <cmath>

namespace cubepack {

ContactForce evaluateContact(const ContactKinematics& k, const PairParameters& p, double dt, Vec3& tangential) {
  ContactForce out;
  const Vec3& n = k.normal;
  const double a = std::sqrt(k.R_bar * k.overlap);  // contact radius (m)

  // Normal: Hertz, F_cn = (4/3) E* a delta; the delta^(1/4) dashpot with coefficient
  // c_n sqrt(6 m k_n), k_n = 2 E* a (= c_n [6 m E sqrt(R delta)/(1 - s^2)]^(1/2) for like materials).
  const double F_cn = (4.0 / 3.0) * p.E_star * a * k.overlap;
  const double v_n = k.v_rel.dot(n);  // > 0 when separating
  const double eta_n = p.c_n * std::sqrt(12.0 * k.m_bar * p.E_star * a) * k.damping;
  const double F_n = std::max(0.0, F_cn - eta_n * v_n);  // the normal force never pulls
  out.normal_elastic = F_cn;
  out.force = -F_n * n;

  // Tangential: Mindlin-Deresiewicz. The history is first rotated into the current tangent plane,
  // keeping its length, then advanced by the tangential relative displacement of this step.
  const Vec3 v_t = k.v_rel - v_n * n;
  const double old_len = tangential.norm();
  tangential -= tangential.dot(n) * n;
  const double proj_len = tangential.norm();
  if (proj_len > 0) tangential *= old_len / proj_len;
  tangential += v_t * dt;

  if (p.mu_s > 0 && F_n > 0) {
    // delta_t,max = mu_s E*/(4 G*) delta_n: the paper's mu_s (2 - s)/(2(1 - s)) delta_n for like materials,
    // and in general the value for which the initial stiffness is Mindlin's 8 G* a.
    const double dt_max = p.mu_s * p.E_star / (4.0 * p.G_star) * k.overlap;
    // The limit is mu_s |F_cn| (the paper's form) or, as a setting, mu_s times the total normal force, with
    // which a sliding impact transfers mu_s times the normal impulse as rigid-body Coulomb theory has it.
    const double F_limit = p.coulomb_on_total_normal ? F_n : F_cn;
    double len = tangential.norm();
    if (len >= dt_max) {
      // Gross sliding: the Coulomb force; the history stays at the slip distance.
      tangential *= dt_max / len;
      out.force += p.mu_s * F_limit * (tangential / dt_max);
      out.sliding = true;
    } else if (len > 0) {
      const double ratio = len / dt_max;
      const double one_minus = 1.0 - ratio;
      const double F_ct = p.mu_s * F_cn * (1.0 - one_minus * std::sqrt(one_minus));
      const double eta_t = p.c_t * std::sqrt(6.0 * p.mu_s * k.m_bar * F_cn * std::sqrt(one_minus) / dt_max) * k.damping;
      // On i the spring pulls along the displacement of j relative to i; the dashpot along v_t.
      Vec3 F_t = F_ct * (tangential / len) + eta_t * v_t;
      const double limit = p.mu_s * F_limit;
      const double F_t_len = F_t.norm();
      if (F_t_len > limit) {
        F_t *= limit / F_t_len;
        out.sliding = true;
      }
      out.force += F_t;
    }
  } else {
    tangential.setZero();
  }

  // Rolling friction, constant directional torque opposing the relative rolling of i on j.
  if (p.mu_r > 0) {
    const Vec3 w_t = k.w_rel - k.w_rel.dot(n) * n;
    const double w_len = w_t.norm();
    if (w_len > 1e-12) out.rolling_torque = -(p.mu_r * k.R_bar * F_cn / w_len) * w_t;
  }
  return out;
}

}  // namespace cubepack
