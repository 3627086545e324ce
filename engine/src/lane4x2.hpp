#pragma once
// Eight lanes as two groups of four side by side, for the contact law on two groups at once: each operation
// is that of Lane4 on each half, so every lane gets the same IEEE operations as in a group of its own, and the
// two halves are independent chains the processor runs interleaved. The law's chain of square roots and
// divisions is longer than what the processor can look ahead over, so one group at a time left it waiting on
// each link.
#include "contact_lanes.hpp"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace cubepack {

struct Lane4x2 {
  Lane4 lo, hi;
};

struct Mask4x2 {
  Mask4 lo, hi;
};

#define CUBEPACK_LANE4X2_BINARY(op)                                                                               \
  [[gnu::always_inline]] inline Lane4x2 operator op(const Lane4x2& a, const Lane4x2& b) {                         \
    return {a.lo op b.lo, a.hi op b.hi};                                                                          \
  }                                                                                                               \
  [[gnu::always_inline]] inline Lane4x2 operator op(double a, const Lane4x2& b) { return {a op b.lo, a op b.hi}; } \
  [[gnu::always_inline]] inline Lane4x2 operator op(const Lane4x2& a, double b) { return {a.lo op b, a.hi op b}; }
CUBEPACK_LANE4X2_BINARY(+)
CUBEPACK_LANE4X2_BINARY(-)
CUBEPACK_LANE4X2_BINARY(*)
CUBEPACK_LANE4X2_BINARY(/)
#undef CUBEPACK_LANE4X2_BINARY

#define CUBEPACK_LANE4X2_COMPARE(op)                                                                              \
  [[gnu::always_inline]] inline Mask4x2 operator op(const Lane4x2& a, const Lane4x2& b) {                         \
    return {a.lo op b.lo, a.hi op b.hi};                                                                          \
  }                                                                                                               \
  [[gnu::always_inline]] inline Mask4x2 operator op(const Lane4x2& a, double b) { return {a.lo op b, a.hi op b}; }
CUBEPACK_LANE4X2_COMPARE(<)
CUBEPACK_LANE4X2_COMPARE(>)
CUBEPACK_LANE4X2_COMPARE(>=)
#undef CUBEPACK_LANE4X2_COMPARE

[[gnu::always_inline]] inline Lane4x2 operator-(const Lane4x2& a) { return {-a.lo, -a.hi}; }
[[gnu::always_inline]] inline Mask4x2 operator&(const Mask4x2& a, const Mask4x2& b) { return {a.lo & b.lo, a.hi & b.hi}; }
[[gnu::always_inline]] inline Mask4x2 operator~(const Mask4x2& a) { return {~a.lo, ~a.hi}; }
[[gnu::always_inline]] inline Lane4x2 sqrt4(const Lane4x2& x) { return {sqrt4(x.lo), sqrt4(x.hi)}; }
[[gnu::always_inline]] inline Lane4x2 select4(const Lane4x2& a, const Lane4x2& b, const Mask4x2& mask) {
  return {select4(a.lo, b.lo, mask.lo), select4(a.hi, b.hi, mask.hi)};
}

/// The kinematics of two groups as one of eight lanes, and the law's results back into the two.
inline ContactLanesOf<Lane4x2> sideBySide(const ContactLanes& a, const ContactLanes& b) {
  return {{a.nx, b.nx}, {a.ny, b.ny}, {a.nz, b.nz}, {a.overlap, b.overlap}, {a.R_bar, b.R_bar},
          {a.m_bar, b.m_bar}, {a.vx, b.vx}, {a.vy, b.vy}, {a.vz, b.vz}, {a.wx, b.wx},
          {a.wy, b.wy}, {a.wz, b.wz}, {a.tx, b.tx}, {a.ty, b.ty}, {a.tz, b.tz}, {a.damping, b.damping}};
}

inline void histories(const ContactLanesOf<Lane4x2>& both, ContactLanes& a, ContactLanes& b) {
  a.tx = both.tx.lo, a.ty = both.ty.lo, a.tz = both.tz.lo;
  b.tx = both.tx.hi, b.ty = both.ty.hi, b.tz = both.tz.hi;
}

inline void halves(const ContactLanesOutOf<Lane4x2>& both, ContactLanesOut& a, ContactLanesOut& b) {
  a = {both.fx.lo, both.fy.lo, both.fz.lo, both.mx.lo, both.my.lo, both.mz.lo};
  b = {both.fx.hi, both.fy.hi, both.fz.hi, both.mx.hi, both.my.hi, both.mz.hi};
}

}  // namespace cubepack

#pragma GCC diagnostic pop
