#pragma once
// Inverse-pole-figure colour (IPF-Z) of a cube: the direction of world z in the cube's frame, reduced by the 48
// operations of cubic symmetry m-3m into the standard stereographic triangle [001]-[101]-[111], as a colour.
#include "cubepack/types.hpp"

namespace cubepack::analysis {

/// World z in the cube's frame reduced into the standard triangle: components (x, y, z) with z >= x >= y >= 0.
[[nodiscard]] Vec3 ipfDirection(const Quat& orientation);

/// RGB in [0, 1]: red at [001], green at [101], blue at [111]; the same for orientations related by any of the
/// cube's 24 rotations.
[[nodiscard]] Vec3 ipfColor(const Quat& orientation);

}  // namespace cubepack::analysis
