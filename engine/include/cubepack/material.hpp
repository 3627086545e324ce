#pragma once
// Material of particles or walls, and the pair parameters the contact law uses.
#include <optional>

namespace cubepack {

/// Over what the dashpots of a contact are sized (docs/physics.md §2).
enum class DampingScope {
  Element,  ///< each element contact has the dashpot of c_n alone: k simultaneous ones damp like c_n sqrt(k)
  Pair,     ///< the element contacts between two bodies share one pair's dashpot, by their stiffness
};

/// A material as a job names it. Damping is given either as c_n/c_t (the paper's form, docs/physics.md §2)
/// or as a coefficient of restitution, which is mapped to c_n (see damping_from_restitution.hpp).
struct Material {
  double density = 2500.0;            ///< density (kg/m^3)
  double youngs_modulus = 1e7;        ///< Young's modulus E (Pa)
  double poisson_ratio = 0.29;        ///< Poisson ratio sigma (-)
  double sliding_friction = 0.3;      ///< sliding friction coefficient mu_s (-)
  double rolling_friction = 0.002;    ///< rolling friction coefficient mu_r (-), torque mu_r * Rbar * |F_cn|
  double damping_normal = 0.3;        ///< normal damping coefficient c_n (-)
  double damping_tangential = 0.3;    ///< tangential damping coefficient c_t (-)
  std::optional<double> restitution;  ///< if set, c_n follows from it (c_t stays damping_tangential) (-)
  DampingScope damping_scope = DampingScope::Element;
};

/// Parameters of one kind of contact (particle-particle or particle-wall), fixed before step 1.
struct PairParameters {
  double E_star = 0;   ///< effective Young's modulus 1/E* = (1-s_i^2)/E_i + (1-s_j^2)/E_j (Pa)
  double G_star = 0;   ///< effective shear modulus 1/G* = (2-s_i)/G_i + (2-s_j)/G_j (Pa)
  double mu_s = 0;     ///< sliding friction (-)
  double mu_r = 0;     ///< rolling friction (-)
  double c_n = 0;      ///< normal damping coefficient (-)
  double c_t = 0;      ///< tangential damping coefficient (-)
  bool damping_per_pair = false;  ///< dashpots scaled by the contact's share of its body pair (DampingScope::Pair)
  bool coulomb_on_total_normal = false;  ///< Coulomb limit mu_s times the total normal force instead of |F_cn|
};

/// What the Coulomb limit of sliding friction is taken on.
enum class CoulombLimit {
  Elastic,  ///< mu_s |F_cn|, the Hertz part alone (the paper's form, docs/physics.md §2)
  Total,    ///< mu_s times the total normal force with its damping, as rigid-body impact theory has it
};

/// Pair parameters of two materials. Friction and damping come from `second`: for a particle-wall pair pass
/// the wall material there, so the wall's own friction and damping govern that contact.
[[nodiscard]] PairParameters pairParameters(const Material& first, const Material& second);

}  // namespace cubepack
