#pragma once
// The contact law of one element-sphere contact (docs/physics.md §2): Hertz normal force with a delta^(1/4)
// dashpot, Mindlin-Deresiewicz tangential force with history and the Coulomb limit, constant directional
// rolling torque. A pure function of the contact's kinematics and its tangential history.
#include "cubepack/material.hpp"
#include "cubepack/types.hpp"

namespace cubepack {

/// Geometry and relative motion of one contact, computed once per contact per step.
struct ContactKinematics {
  Vec3 normal;           ///< unit normal from sphere i to sphere j (or to the wall) (-)
  double overlap = 0;    ///< delta_n > 0 (m)
  double R_bar = 0;      ///< effective radius R_i R_j / (R_i + R_j), or R_i for a wall (m)
  double m_bar = 0;      ///< effective mass from the body masses (kg)
  Vec3 v_rel;            ///< velocity of j relative to i at the contact point (m/s)
  Vec3 w_rel;            ///< angular velocity of i minus that of j (rad/s)
  double damping = 1;    ///< factor on both dashpots: 1, or the contact's share of its body pair (-)
};

/// Forces on sphere i (those on j are equal and opposite) and the rolling torque on body i.
struct ContactForce {
  Vec3 force = Vec3::Zero();           ///< total force on i (N)
  Vec3 rolling_torque = Vec3::Zero();  ///< rolling friction torque on i; on j it is the opposite (N m)
  double normal_elastic = 0;           ///< |F_cn| (N)
  bool sliding = false;                ///< the Coulomb limit was reached
};

/// Evaluate the law. `tangential` is the accumulated tangential displacement delta_t of this contact (m):
/// it is rotated into the current tangent plane, advanced by v_t dt and capped at delta_t,max here.
[[nodiscard]] ContactForce evaluateContact(const ContactKinematics& k, const PairParameters& p, double dt,
                                           Vec3& tangential);

/// Hertz elastic normal force (4/3) E* sqrt(R) delta^(3/2) (N).
[[nodiscard]] inline double hertzForce(double E_star, double R_bar, double overlap) {
  return (4.0 / 3.0) * E_star * std::sqrt(R_bar * overlap) * overlap;
}

}  // namespace cubepack
