#pragma once
// Map between the normal damping coefficient c_n of the delta^(1/4) dashpot and the coefficient of
// restitution e of a binary collision.
//
// With F = (4/3)E* sqrt(R) d^(3/2) and F_d = -c_n sqrt(12 m E* sqrt(R d)) v, scaling d by the maximum Hertz
// overlap and time by its time scale gives x'' = -x^(3/2) - 3 c_n x^(1/4) x' (in units where K = m = v0 = 1):
// the restitution depends on c_n only, not on the impact speed, mass or stiffness. The normal force never
// pulls, so the contact ends when the total force first reaches zero during unloading, and e is the
// separation speed then (afterwards the bodies move apart force-free).
namespace cubepack {

/// Restitution of one collision for damping coefficient c_n >= 0, by integrating the scaled equation.
[[nodiscard]] double restitutionFromDamping(double c_n);

/// Inverse of restitutionFromDamping for e in (0, 1]; e = 1 gives 0.
[[nodiscard]] double dampingFromRestitution(double e);

}  // namespace cubepack
