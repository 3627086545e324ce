#pragma once
// Multi-sphere shape templates and their mass properties (docs/physics.md §1).
#include <string>
#include <vector>

#include "cubepack/types.hpp"

namespace cubepack {

/// How mass and inertia of a shape are obtained.
enum class MassModel {
  Union,  ///< integrated numerically over the union of the element spheres (default)
  Solid,  ///< the solid the spheres stand for: cube/cuboid m = rho*V, I = m(b^2+c^2)/12; a sphere 2/5 mR^2
};

/// The geometric description of a shape, as a job gives it.
struct ShapeSpec {
  enum class Type { Sphere, Cube, Cuboid, Spheres };
  Type type = Type::Cube;
  double radius = 0;             ///< sphere radius (m), Type::Sphere
  Vec3 sides{0.01, 0.01, 0.01};  ///< edge lengths a, b, c (m), cube and cuboid
  int spheres_per_edge = 4;      ///< n element spheres along the longest edge (-), cube and cuboid
  double sphere_radius = 0;      ///< element sphere radius r (m); 0 means the default: min(longest side/(n + 2), shortest side/4)
  std::vector<Vec3> centres;     ///< element sphere centres in the shape frame (m), Type::Spheres
  std::vector<double> radii;     ///< element sphere radii (m), Type::Spheres
};

/// The default element sphere radius of a cube or cuboid with n spheres along its longest edge L:
/// min(L/(n + 2), shortest edge/4), which is a/6 for the default cube, n = 4 (m). For a cube the spacing
/// s = (a - 2r)/(n - 1) is then n r/(n - 1): neighbours overlap for n > 2 and touch for n = 2, so a face has no
/// gaps another body's spheres can sink into; a long cuboid keeps flat faces.
[[nodiscard]] double defaultSphereRadius(const ShapeSpec& spec);

/// Mass properties of a template with their numerical error (zero for closed forms).
struct MassProperties {
  double volume = 0;            ///< volume (m^3)
  double volume_error = 0;      ///< estimated absolute error of `volume` (m^3)
  Vec3 centre = Vec3::Zero();   ///< centre of volume in the shape frame (m)
  Mat3 inertia_per_density = Mat3::Zero();  ///< inertia tensor about the centre / density (m^5)
  double inertia_error = 0;     ///< estimated absolute error of its entries (m^5)
};

/// A shape stored once: element spheres in the body's principal frame, centred on the centre of mass.
/// A body is a template id and a pose.
struct ShapeTemplate {
  ShapeSpec spec;
  std::vector<Vec3> centres;     ///< element sphere centres, principal frame (m)
  std::vector<double> radii;     ///< element sphere radii (m)
  std::vector<bool> surface;     ///< true for spheres that can touch anything (kept in the contact search)
  double mass = 0;               ///< (kg)
  Vec3 inertia = Vec3::Zero();   ///< principal moments of inertia (kg m^2)
  Quat shape_to_principal = Quat::Identity();  ///< rotates shape-frame vectors into the principal frame
  Vec3 shape_centre = Vec3::Zero();  ///< centre of mass in the shape frame (m)
  MassProperties mass_properties;    ///< per unit density, with errors
  double bounding_radius = 0;    ///< largest |centre| + radius over the spheres (m)
  double min_radius = 0;         ///< smallest element radius (m)
  int surfaceCount() const;
};

/// Element sphere layout of a shape in its own frame (no mass properties yet).
/// Cube/cuboid: an n_x x n_y x n_z lattice whose envelope just fits the box; interior lattice sites are
/// marked as not surface. Spheres: the list as given; a sphere whose whole surface lies inside the others is
/// marked interior.
void layoutSpheres(const ShapeSpec& spec, std::vector<Vec3>& centres, std::vector<double>& radii,
                   std::vector<bool>& surface);

/// Volume, centre and inertia of the union of spheres, integrating exactly along z and by the midpoint rule
/// on a `resolution` x `resolution` grid in x-y; the error estimate is the change from half that resolution.
[[nodiscard]] MassProperties unionMassProperties(const std::vector<Vec3>& centres, const std::vector<double>& radii,
                                                 int resolution = 256);

/// Build a template: layout, mass properties (union or solid), principal frame.
[[nodiscard]] ShapeTemplate makeTemplate(const ShapeSpec& spec, double density, MassModel model,
                                         int resolution = 256);

}  // namespace cubepack
