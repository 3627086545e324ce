#pragma once
// Colours of coordination numbers: one distinct colour per whole number 0..max, and their colour bar.
#include <vtkLookupTable.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

namespace cubepack::render {

/// An indexed table: value k (0 <= k <= max_cn) has its own colour, annotated "k".
[[nodiscard]] vtkSmartPointer<vtkLookupTable> coordinationColors(int max_cn);

/// A vertical bar of the table's swatches with their numbers, titled "CN", at the right edge of the image;
/// the position and size are fractions of the viewport.
void addCoordinationBar(vtkRenderer& renderer, vtkLookupTable& colors, int font_size);

}  // namespace cubepack::render
