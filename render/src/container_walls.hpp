#pragma once
// The container drawn around a bed: floor, side walls, and for a periodic cell the outline of the cell.
#include <vtkRenderer.h>

#include "cubepack/container.hpp"
#include "cubepack/types.hpp"

namespace cubepack::render {

/// Add the container, displaced by `offset` (m), up to `height` (m) above its floor. The walls are drawn
/// with their faces towards the viewer culled, so only the inner faces of the far walls show and no wall ever
/// hides the bed. With `walls` false, only the floor.
void addContainer(vtkRenderer& renderer, const ContainerSpec& container, const Vec3& offset, double height, bool walls);

}  // namespace cubepack::render
