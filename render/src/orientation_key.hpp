#pragma once
// The colour key of the orientation colouring: the standard stereographic triangle [001]-[101]-[111], each
// direction in the colour ipfColor gives a cube whose frame sees world z along it, drawn in pixel coordinates.
#include <vtkRenderer.h>

namespace cubepack::render {

/// Add the key to `renderer` with its lower-left corner at (x, y) pixels from the lower-left of the image, the
/// [001]-[101] edge `size` pixels long; labels in `font_size` points.
void addOrientationKey(vtkRenderer& renderer, double x, double y, double size, int font_size);

}  // namespace cubepack::render
