#pragma once
// The contact law of cubepack/contact_model.hpp evaluated for four contacts at once, one per lane of a vector
// of four doubles (GCC vector extensions: AVX where the target has it, pairs of SSE2 registers or scalar code
// where not). Every lane runs the same instructions, with each branch of the law computed and the lane's own
// branch selected, so a contact's result does not depend on which lane, batch or thread it is evaluated in.
// evaluateContact stays the reference: tests/test_contact_lanes.cpp checks that both agree.
#include <cmath>
#ifdef __AVX__
#include <immintrin.h>
#endif

#include "cubepack/material.hpp"
#include "cubepack/types.hpp"

// Without AVX (the sanitizer build) GCC warns that passing these 32-byte vectors by value has another ABI
// than with AVX; every function here is inline and internal to the engine, so no ABI is ever crossed.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace cubepack {

using Lane4 = double __attribute__((vector_size(32)));

inline Lane4 sqrt4(Lane4 x) {
#ifdef __AVX__
  return _mm256_sqrt_pd(x);
#else
  Lane4 r;
  for (int l = 0; l < 4; ++l) r[l] = std::sqrt(x[l]);
  return r;
#endif
}

/// Kinematics of four contacts (see ContactKinematics), component by component; with L = Lane4x2, of eight.
template <class L>
struct ContactLanesOf {
  L nx, ny, nz;     ///< unit normal from i to j (or to the wall)
  L overlap;        ///< delta_n > 0 (m)
  L R_bar, m_bar;   ///< effective radius (m) and mass (kg)
  L vx, vy, vz;     ///< velocity of j relative to i at the contact point (m/s)
  L wx, wy, wz;     ///< angular velocity of i minus that of j (rad/s)
  L tx, ty, tz;     ///< tangential history delta_t (m): in, and out advanced as evaluateContact does
  L damping;        ///< factor on both dashpots (ContactKinematics::damping)

  /// Lane l from one contact.
  void set(int l, const Vec3& n, double delta, double R, double m, const Vec3& v, const Vec3& w, const Vec3& t,
           double damping_factor = 1) {
    nx[l] = n.x(); ny[l] = n.y(); nz[l] = n.z();
    overlap[l] = delta;
    R_bar[l] = R;
    m_bar[l] = m;
    vx[l] = v.x(); vy[l] = v.y(); vz[l] = v.z();
    wx[l] = w.x(); wy[l] = w.y(); wz[l] = w.z();
    tx[l] = t.x(); ty[l] = t.y(); tz[l] = t.z();
    damping[l] = damping_factor;
  }
};

using ContactLanes = ContactLanesOf<Lane4>;

/// Force on i and rolling torque on i of four (or eight) contacts.
template <class L>
struct ContactLanesOutOf {
  L fx, fy, fz;
  L mx, my, mz;
};

using ContactLanesOut = ContactLanesOutOf<Lane4>;

using Mask4 = decltype(Lane4{} < Lane4{});

inline Lane4 select4(Lane4 a, Lane4 b, Mask4 mask) { return mask ? a : b; }

/// A pair's parameters with the slip distance's factor that depends on them alone, for a batch of groups to
/// make once: a batch's stores go through pointers to doubles, which as far as the compiler can tell might
/// change the caller's parameters, so it reloaded them and took this division again for every group.
struct LanesLaw {
  explicit LanesLaw(const PairParameters& pair)
      : p(pair), slip_per_overlap(pair.mu_s > 0 ? pair.mu_s * pair.E_star / (4.0 * pair.G_star) : 0) {}
  PairParameters p;
  double slip_per_overlap;  ///< mu_s E* / (4 G*): the slip distance over the overlap (with sliding friction)
};

/// The law of evaluateContact on four contacts; the histories in `k` are advanced in place. Always inlined: as
/// a call it kept the four contacts' kinematics in memory and made the caller reload every pointer after it.
/// The same operations on every lane whatever L is, so a contact's result does not depend on L either.
template <class L>
[[gnu::always_inline]] inline void evaluateContactLanes(ContactLanesOf<L>& k, const LanesLaw& law, double dt,
                                                        ContactLanesOutOf<L>& out) {
  const PairParameters& p = law.p;
  const L zero{};
  const L one = zero + 1.0;
  const L a = sqrt4(k.R_bar * k.overlap);  // contact radius (m)

  // Normal: Hertz with the delta^(1/4) dashpot; the normal force never pulls.
  const L F_cn = (4.0 / 3.0) * p.E_star * a * k.overlap;
  const L v_n = k.vx * k.nx + k.vy * k.ny + k.vz * k.nz;
  const L eta_n = p.c_n * sqrt4(12.0 * k.m_bar * p.E_star * a) * k.damping;
  const L F_raw = F_cn - eta_n * v_n;
  const L F_n = select4(F_raw, zero, F_raw > zero);
  L fx = -F_n * k.nx, fy = -F_n * k.ny, fz = -F_n * k.nz;

  // Tangential: the history rotated into the tangent plane keeping its length, then advanced by v_t dt.
  const L vtx = k.vx - v_n * k.nx, vty = k.vy - v_n * k.ny, vtz = k.vz - v_n * k.nz;
  L tx = k.tx, ty = k.ty, tz = k.tz;
  const L old_len = sqrt4(tx * tx + ty * ty + tz * tz);
  const L t_n = tx * k.nx + ty * k.ny + tz * k.nz;
  tx = tx - t_n * k.nx;
  ty = ty - t_n * k.ny;
  tz = tz - t_n * k.nz;
  const L proj_len = sqrt4(tx * tx + ty * ty + tz * tz);
  const auto projected = proj_len > zero;
  const L keep = old_len / proj_len;
  tx = select4(tx * keep, tx, projected);
  ty = select4(ty * keep, ty, projected);
  tz = select4(tz * keep, tz, projected);
  tx = tx + vtx * dt;
  ty = ty + vty * dt;
  tz = tz + vtz * dt;

  if (p.mu_s > 0) {
    const auto active = F_n > zero;
    const L dt_max = law.slip_per_overlap * k.overlap;
    const L F_limit = p.coulomb_on_total_normal ? F_n : F_cn;
    const L len = sqrt4(tx * tx + ty * ty + tz * tz);
    const auto sliding = len >= dt_max;
    const auto partial = (len > zero) & ~sliding;
    // Gross sliding: the Coulomb force, the history held at the slip distance.
    const L cap = dt_max / len;
    const L stx = tx * cap, sty = ty * cap, stz = tz * cap;
    const L coulomb = p.mu_s * F_limit;
    const L sfx = fx + coulomb * (stx / dt_max), sfy = fy + coulomb * (sty / dt_max), sfz = fz + coulomb * (stz / dt_max);
    // Partial slip: the Mindlin-Deresiewicz spring and its dashpot, capped at the Coulomb force.
    const L one_minus = one - len / dt_max;
    const L root = sqrt4(select4(one_minus, zero, partial));
    const L F_ct = p.mu_s * F_cn * (one - one_minus * root);
    const L eta_t = p.c_t * sqrt4(6.0 * p.mu_s * k.m_bar * F_cn * root / dt_max) * k.damping;
    L ptx = F_ct * (tx / len) + eta_t * vtx, pty = F_ct * (ty / len) + eta_t * vty,
          ptz = F_ct * (tz / len) + eta_t * vtz;
    const L pt_len = sqrt4(ptx * ptx + pty * pty + ptz * ptz);
    const auto capped = pt_len > coulomb;
    const L shrink = coulomb / pt_len;
    ptx = select4(ptx * shrink, ptx, capped);
    pty = select4(pty * shrink, pty, capped);
    ptz = select4(ptz * shrink, ptz, capped);
    const auto slide_here = active & sliding, partial_here = active & partial;
    fx = select4(sfx, select4(fx + ptx, fx, partial_here), slide_here);
    fy = select4(sfy, select4(fy + pty, fy, partial_here), slide_here);
    fz = select4(sfz, select4(fz + ptz, fz, partial_here), slide_here);
    tx = select4(stx, select4(tx, zero, active), slide_here);
    ty = select4(sty, select4(ty, zero, active), slide_here);
    tz = select4(stz, select4(tz, zero, active), slide_here);
  } else {
    tx = ty = tz = zero;
  }
  k.tx = tx;
  k.ty = ty;
  k.tz = tz;
  out.fx = fx;
  out.fy = fy;
  out.fz = fz;

  // Rolling friction, constant directional torque opposing the relative rolling of i on j.
  out.mx = out.my = out.mz = zero;
  if (p.mu_r > 0) {
    const L w_n = k.wx * k.nx + k.wy * k.ny + k.wz * k.nz;
    const L wtx = k.wx - w_n * k.nx, wty = k.wy - w_n * k.ny, wtz = k.wz - w_n * k.nz;
    const L w_len = sqrt4(wtx * wtx + wty * wty + wtz * wtz);
    const auto rolling = w_len > 1e-12;
    const L s = -(p.mu_r * k.R_bar * F_cn / w_len);
    out.mx = select4(s * wtx, zero, rolling);
    out.my = select4(s * wty, zero, rolling);
    out.mz = select4(s * wtz, zero, rolling);
  }
}

/// The same for a caller with the parameters alone.
inline void evaluateContactLanes(ContactLanes& k, const PairParameters& p, double dt, ContactLanesOut& out) {
  evaluateContactLanes(k, LanesLaw(p), dt, out);
}

}  // namespace cubepack

#pragma GCC diagnostic pop
