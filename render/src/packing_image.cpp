#include "cubepack/render/packing_image.hpp"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkDataSetSurfaceFilter.h>
#include <vtkGlyph3DMapper.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSphereSource.h>
#include <vtkLight.h>
#include <vtkLightKit.h>
#include <vtkNew.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTextRenderer.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "container_walls.hpp"
#include "coordination_legend.hpp"
#include "cubepack/render/render_service.hpp"
#include "orientation_key.hpp"
#include "packing_grid.hpp"

namespace cubepack::render {

const char* imageColoringName(ImageColoring coloring) {
  return coloring == ImageColoring::Coordination ? "cn" : "orientation";
}

std::optional<ImageColoring> imageColoringFromName(std::string_view name) {
  if (name == "orientation") return ImageColoring::Orientation;
  if (name == "cn") return ImageColoring::Coordination;
  return std::nullopt;
}

namespace {

/// The title's font size: `wanted`, or less so that the title fits within `max_width` pixels (a study
/// member's name is long enough to run off both edges of a picture at the wanted size).
int fittedFontSize(vtkTextProperty& tp, const std::string& text, int wanted, int max_width, int dpi) {
  vtkTextRenderer* measure = vtkTextRenderer::GetInstance();
  int size = wanted;
  for (; size > 8; --size) {
    tp.SetFontSize(size);
    int box[4];
    if (!measure || !measure->GetBoundingBox(&tp, text, box, dpi) || box[1] - box[0] <= max_width) break;
  }
  return size;
}

std::string titleOf(const PackingFrame& frame) {
  char text[256];
  if (std::isfinite(frame.density))
    std::snprintf(text, sizeof text, "t = %.3f s   density %.3f", frame.time, frame.density);
  else
    std::snprintf(text, sizeof text, "t = %.3f s", frame.time);
  std::string title = frame.name.empty() ? std::string(text) : frame.name + "   " + text;
  if (!frame.phase.empty()) title += "   (" + frame.phase + ")";
  return title;
}

/// The centre of the bed in the cut: the mid-plane y of the container, moved with it.
double cutPlaneY(const Snapshot& snapshot) { return snapshot.container_offset.y(); }

/// The element spheres of the bodies that are not boxes (poly-vertex cells), as points with their radius and
/// their body's cell arrays, for drawing as spheres; nothing when every body is a box.
vtkSmartPointer<vtkPolyData> elementSpheres(vtkUnstructuredGrid& grid) {
  vtkDataArray* radius = grid.GetPointData()->GetArray(arrays::kRadius);
  vtkCellData* cells = grid.GetCellData();
  auto spheres = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  spheres->GetPointData()->CopyAllocate(nullptr);
  vtkNew<vtkDoubleArray> radii;
  radii->SetName(arrays::kRadius);
  std::vector<vtkSmartPointer<vtkDataArray>> copies;
  for (int a = 0; a < cells->GetNumberOfArrays(); ++a) {
    vtkSmartPointer<vtkDataArray> copy;
    copy.TakeReference(cells->GetArray(a)->NewInstance());
    copy->SetName(cells->GetArray(a)->GetName());
    copy->SetNumberOfComponents(cells->GetArray(a)->GetNumberOfComponents());
    copies.push_back(copy);
  }
  for (vtkIdType c = 0; c < grid.GetNumberOfCells(); ++c) {
    if (grid.GetCellType(c) != VTK_POLY_VERTEX) continue;
    const vtkIdType* ids = nullptr;
    vtkIdType count = 0;
    grid.GetCellPoints(c, count, ids);
    for (vtkIdType k = 0; k < count; ++k) {
      points->InsertNextPoint(grid.GetPoint(ids[k]));
      radii->InsertNextValue(radius->GetTuple1(ids[k]));
      for (int a = 0; a < cells->GetNumberOfArrays(); ++a) copies[a]->InsertNextTuple(c, cells->GetArray(a));
    }
  }
  if (points->GetNumberOfPoints() == 0) return nullptr;
  spheres->SetPoints(points);
  spheres->GetPointData()->AddArray(radii);
  for (auto& copy : copies) spheres->GetPointData()->AddArray(copy);
  return spheres;
}

}  // namespace

std::vector<std::uint8_t> packingPng(const Snapshot& snapshot, const PackingFrame& frame,
                                     const PackingImageSettings& settings) {
  // The data sets are built on the caller's thread; only drawing goes to the render thread.
  vtkSmartPointer<vtkUnstructuredGrid> grid = packingGrid(snapshot, frame);
  vtkSmartPointer<vtkUnstructuredGrid> shown = grid;
  if (settings.cut) {
    // Keep the far half (centres at or beyond the mid-plane y): the camera looks from -y, so the cut face shows
    // the interior.
    std::vector<bool> keep(snapshot.bodyCount());
    for (int b = 0; b < snapshot.bodyCount(); ++b) keep[b] = drawnCentre(snapshot, b).y() >= cutPlaneY(snapshot);
    shown = packingGrid(snapshot, frame, &keep);
  }

  double bounds[6] = {0, 0, 0, 0, 0, 0};
  if (grid->GetNumberOfCells() > 0) grid->GetBounds(bounds);
  const ContainerSpec& c = snapshot.container;
  const double floor = c.floor_z + snapshot.container_offset.z();
  const double top = std::max(bounds[5], floor);
  const double half_x = c.type == ContainerSpec::Type::Cylinder ? c.diameter / 2 : c.width / 2;
  const double half_y = c.type == ContainerSpec::Type::Cylinder ? c.diameter / 2 : c.depth / 2;
  const double bed = top - floor;
  const double wall_height = std::max(1.1 * bed, 0.25 * std::max(half_x, half_y));

  int max_cn = 8;
  if (vtkDataArray* cn = grid->GetCellData()->GetArray(arrays::kCoordination))
    if (grid->GetNumberOfCells() > 0) max_cn = std::max(max_cn, static_cast<int>(cn->GetRange()[1]));

  const int width = settings.width;
  const int height = settings.height;
  const std::string title = titleOf(frame);

  return RenderService::shared().renderPng(width, height, [&](vtkRenderWindow& window) {
    // The title in a band of its own along the top, so no bed reaches into it; the band takes the colour
    // the scene's gradient ends in.
    const double band = std::min(0.15, 1.9 * std::max(12, height / 28) / height);
    vtkNew<vtkRenderer> title_band;
    title_band->SetViewport(0, 1 - band, 1, 1);
    title_band->SetBackground(0.82, 0.85, 0.9);
    window.AddRenderer(title_band);
    vtkNew<vtkRenderer> renderer;
    renderer->SetViewport(0, 0, 1, 1 - band);
    renderer->SetBackground(1.0, 1.0, 1.0);
    renderer->SetBackground2(0.82, 0.85, 0.9);
    renderer->GradientBackgroundOn();
    window.AddRenderer(renderer);

    vtkNew<vtkDataSetSurfaceFilter> surface;
    surface->SetInputData(shown);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputConnection(surface->GetOutputPort());
    mapper->SetScalarModeToUseCellFieldData();
    vtkSmartPointer<vtkLookupTable> cn_colors = coordinationColors(max_cn);
    if (settings.color_by == ImageColoring::Orientation) {
      mapper->SelectColorArray(arrays::kOrientationColor);
      mapper->SetColorModeToDirectScalars();
    } else {
      mapper->SelectColorArray(arrays::kCoordination);
      mapper->SetLookupTable(cn_colors);
      mapper->SetColorModeToMapScalars();
      mapper->UseLookupTableScalarRangeOn();
    }
    mapper->ScalarVisibilityOn();
    vtkNew<vtkActor> bodies;
    bodies->SetMapper(mapper);
    vtkProperty* p = bodies->GetProperty();
    p->SetInterpolationToFlat();
    p->SetAmbient(0.25);
    p->SetDiffuse(0.75);
    p->SetSpecular(0.15);
    p->SetSpecularPower(20);
    // Dark edges keep neighbouring faces of one colour apart.
    p->EdgeVisibilityOn();
    p->SetEdgeColor(0.12, 0.12, 0.12);
    p->SetLineWidth(std::max(1.0, width / 1280.0));
    renderer->AddActor(bodies);

    // Bodies of other shapes: their element spheres, coloured as their body.
    if (vtkSmartPointer<vtkPolyData> spheres = elementSpheres(*shown)) {
      vtkNew<vtkSphereSource> ball;
      ball->SetRadius(1.0);
      ball->SetThetaResolution(16);
      ball->SetPhiResolution(12);
      vtkNew<vtkGlyph3DMapper> glyphs;
      glyphs->SetInputData(spheres);
      glyphs->SetSourceConnection(ball->GetOutputPort());
      glyphs->SetScaleArray(arrays::kRadius);
      glyphs->SetScaleModeToScaleByMagnitude();
      glyphs->SetScalarModeToUsePointFieldData();
      if (settings.color_by == ImageColoring::Orientation) {
        glyphs->SelectColorArray(arrays::kOrientationColor);
        glyphs->SetColorModeToDirectScalars();
      } else {
        glyphs->SelectColorArray(arrays::kCoordination);
        glyphs->SetLookupTable(cn_colors);
        glyphs->UseLookupTableScalarRangeOn();
      }
      vtkNew<vtkActor> balls;
      balls->SetMapper(glyphs);
      balls->GetProperty()->SetSpecular(0.2);
      renderer->AddActor(balls);
    }

    addContainer(*renderer, c, snapshot.container_offset, wall_height, !settings.hide_walls);

    // Three-quarter view: from the front left, about 30 degrees above the horizon.
    const double cx = snapshot.container_offset.x(), cy = snapshot.container_offset.y();
    const double cz = floor + 0.45 * std::max(bed, 0.2 * half_x);
    vtkCamera* camera = renderer->GetActiveCamera();
    camera->SetFocalPoint(cx, cy, cz);
    camera->SetPosition(cx - 0.55, cy - 1.0, cz + 0.72);
    camera->SetViewUp(0, 0, 1);
    camera->SetViewAngle(30);
    renderer->ResetCamera();
    camera->Zoom(1.05);
    // The bed left of centre, leaving the right edge to the legend.
    camera->SetWindowCenter(0.22, 0.0);
    renderer->ResetCameraClippingRange();

    vtkNew<vtkLightKit> lights;
    lights->SetKeyLightIntensity(0.85);
    lights->AddLightsToRenderer(renderer);

    const int font = std::max(10, height / 40);
    vtkNew<vtkTextActor> heading;
    heading->SetInput(title.c_str());
    vtkTextProperty* tp = heading->GetTextProperty();
    tp->SetColor(0.05, 0.05, 0.05);
    tp->BoldOn();
    tp->SetFontSize(fittedFontSize(*tp, title, std::max(12, height / 28), width * 96 / 100, window.GetDPI()));
    tp->SetJustificationToCentered();
    tp->SetVerticalJustificationToCentered();
    heading->SetDisplayPosition(width / 2, static_cast<int>(height * (1 - band / 2)));
    title_band->AddActor2D(heading);

    if (settings.color_by == ImageColoring::Orientation) {
      const double size = 0.19 * std::min(width, height);
      addOrientationKey(*renderer, width - size - 3.5 * font, 2.5 * font, size, font);
    } else {
      addCoordinationBar(*renderer, *cn_colors, font);
    }
  });
}

}  // namespace cubepack::render
