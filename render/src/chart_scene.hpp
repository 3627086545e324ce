#pragma once
// A chart put on a renderer of an off-screen window, laid out before the window draws it.
#include <vtkChartXY.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

namespace cubepack::render {

/// Add `chart` to `renderer` (of `window`) through a context scene, and lay it out with a first draw: the
/// plots' transforms follow the axes' positions, which the chart knows only once it has measured the axes'
/// labels in a paint, so a chart drawn once had its data shifted sideways from its ticks by up to the width
/// of a label (11 pixels in a 1280-pixel chart, 0.3 on a Γ axis of 0 to 32).
void showLaidOut(vtkChartXY& chart, vtkRenderer& renderer, vtkRenderWindow& window);

}  // namespace cubepack::render
