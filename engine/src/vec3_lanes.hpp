#pragma once
// Three-vectors of four contacts or spheres in lanes (one Lane4 per component), with the gathers of the
// bodies' and spheres' vectors into lanes and the transposes back. The arithmetic is componentwise, one IEEE
// operation per lane as Eigen's Vec3 does it per component, so kinematics written with these take the same
// operations in the same order as their scalar form and give the same bits.
#include "contact_lanes.hpp"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace cubepack {

using Pair2 = double __attribute__((vector_size(16)));
// The same vectors at any double's address: loads and stores of doubles to the compiler's alias analysis (a
// copy through memcpy would be one of bytes, that might change any pointer held in memory).
using Pair2Unaligned = double __attribute__((vector_size(16), aligned(8)));
using Lane4Unaligned = double __attribute__((vector_size(32), aligned(8)));

inline Pair2 load2(const double* p) { return *reinterpret_cast<const Pair2Unaligned*>(p); }
inline void store2(double* p, Pair2 v) { *reinterpret_cast<Pair2Unaligned*>(p) = v; }
inline Lane4 load4(const double* p) { return *reinterpret_cast<const Lane4Unaligned*>(p); }
inline void store4(double* p, Lane4 v) { *reinterpret_cast<Lane4Unaligned*>(p) = v; }

struct Vec3Lanes {
  Lane4 x, y, z;
};

inline Vec3Lanes operator+(const Vec3Lanes& a, const Vec3Lanes& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3Lanes operator-(const Vec3Lanes& a, const Vec3Lanes& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3Lanes operator-(const Vec3Lanes& a) { return {-a.x, -a.y, -a.z}; }
inline Vec3Lanes operator*(Lane4 s, const Vec3Lanes& a) { return {s * a.x, s * a.y, s * a.z}; }
inline Vec3Lanes operator/(const Vec3Lanes& a, Lane4 s) { return {a.x / s, a.y / s, a.z / s}; }
/// As Eigen's cross: (a1 b2 - a2 b1, a2 b0 - a0 b2, a0 b1 - a1 b0).
inline Vec3Lanes cross(const Vec3Lanes& a, const Vec3Lanes& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

/// v[idx[0]], ..., v[idx[3]] in lanes: two loads of x and y and a scalar z each, no read past a vector.
template <class Index>
inline Vec3Lanes gather(const Vec3* v, const Index* idx) {
  const double *a = v[idx[0]].data(), *b = v[idx[1]].data(), *c = v[idx[2]].data(), *d = v[idx[3]].data();
  const Lane4 ac = __builtin_shufflevector(load2(a), load2(c), 0, 1, 2, 3);  // x0 y0 x2 y2
  const Lane4 bd = __builtin_shufflevector(load2(b), load2(d), 0, 1, 2, 3);  // x1 y1 x3 y3
  return {__builtin_shufflevector(ac, bd, 0, 4, 2, 6), __builtin_shufflevector(ac, bd, 1, 5, 3, 7),
          Lane4{a[2], b[2], c[2], d[2]}};
}

template <class Index>
inline Lane4 gather(const double* v, const Index* idx) {
  return Lane4{v[idx[0]], v[idx[1]], v[idx[2]], v[idx[3]]};
}

/// The four contacts' vectors one by one: x and y of lane l as a pair, and its z.
struct Vec3Rows {
  Pair2 xy[4];
  double z[4];
};

inline Vec3Rows rows(const Vec3Lanes& v) {
  const Lane4 even = __builtin_shufflevector(v.x, v.y, 0, 4, 2, 6);  // x0 y0 x2 y2
  const Lane4 odd = __builtin_shufflevector(v.x, v.y, 1, 5, 3, 7);   // x1 y1 x3 y3
  return {{__builtin_shufflevector(even, even, 0, 1), __builtin_shufflevector(odd, odd, 0, 1),
           __builtin_shufflevector(even, even, 2, 3), __builtin_shufflevector(odd, odd, 2, 3)},
          {v.z[0], v.z[1], v.z[2], v.z[3]}};
}

inline void addTo(Vec3& sum, Pair2 xy, double z) {
  store2(sum.data(), load2(sum.data()) + xy);
  sum.z() += z;
}
inline void subtractFrom(Vec3& sum, Pair2 xy, double z) {
  store2(sum.data(), load2(sum.data()) - xy);
  sum.z() -= z;
}
inline void storeTo(Vec3& v, Pair2 xy, double z) {
  store2(v.data(), xy);
  v.z() = z;
}

/// Four rows of four doubles from four lanes (a 4 x 4 transpose): row l is (a[l], b[l], c[l], d[l]).
inline void transpose(Lane4 a, Lane4 b, Lane4 c, Lane4 d, Lane4 row[4]) {
  const Lane4 ab_even = __builtin_shufflevector(a, b, 0, 4, 2, 6), ab_odd = __builtin_shufflevector(a, b, 1, 5, 3, 7);
  const Lane4 cd_even = __builtin_shufflevector(c, d, 0, 4, 2, 6), cd_odd = __builtin_shufflevector(c, d, 1, 5, 3, 7);
  row[0] = __builtin_shufflevector(ab_even, cd_even, 0, 1, 4, 5);
  row[1] = __builtin_shufflevector(ab_odd, cd_odd, 0, 1, 4, 5);
  row[2] = __builtin_shufflevector(ab_even, cd_even, 2, 3, 6, 7);
  row[3] = __builtin_shufflevector(ab_odd, cd_odd, 2, 3, 6, 7);
}

}  // namespace cubepack

#pragma GCC diagnostic pop
