#include "orientation_key.hpp"

#include <vtkActor2D.h>
#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty2D.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>

#include "cubepack/analysis/ipf_color.hpp"

namespace cubepack::render {

namespace {

/// Stereographic projection from the south pole: the directions of the triangle land in [0, 0.414] x [0, 0.366].
Eigen::Vector2d project(const Vec3& d) { return Eigen::Vector2d(d.x(), d.y()) / (1 + d.z()); }

void addLabel(vtkRenderer& renderer, const char* text, double x, double y, int font_size, int justification) {
  vtkNew<vtkTextActor> label;
  label->SetInput(text);
  label->SetDisplayPosition(static_cast<int>(x), static_cast<int>(y));
  vtkTextProperty* p = label->GetTextProperty();
  p->SetFontSize(font_size);
  p->SetColor(0.1, 0.1, 0.1);
  p->SetJustification(justification);
  p->SetVerticalJustificationToCentered();
  renderer.AddActor2D(label);
}

}  // namespace

void addOrientationKey(vtkRenderer& renderer, double x0, double y0, double size, int font_size) {
  const Vec3 z001 = Vec3(0, 0, 1);
  const Vec3 z101 = Vec3(1, 0, 1).normalized();
  const Vec3 z111 = Vec3(1, 1, 1).normalized();
  const double scale = size / project(z101).x();
  auto toPixel = [&](const Vec3& d) {
    const Eigen::Vector2d p = project(d) * scale;
    return Eigen::Vector2d(x0 + p.x(), y0 + p.y());
  };

  // Rays from [001] to points of the arc [101]-[111]: great circles through [001] project to straight lines
  // and normalised blends of [101] and [111] lie on their great circle, so both straight edges and the arc
  // are exact.
  constexpr int kRays = 48;
  constexpr int kSteps = 48;
  vtkNew<vtkPoints> points;
  vtkNew<vtkUnsignedCharArray> colors;
  colors->SetNumberOfComponents(3);
  for (int i = 0; i <= kRays; ++i) {
    const double t = double(i) / kRays;
    const Vec3 arc = ((1 - t) * z101 + t * z111).normalized();
    for (int j = 0; j <= kSteps; ++j) {
      const double s = double(j) / kSteps;
      const Vec3 d = ((1 - s) * z001 + s * arc).normalized();
      const Eigen::Vector2d p = toPixel(d);
      points->InsertNextPoint(p.x(), p.y(), 0);
      // A cube whose frame sees world z along d: q turns d onto z.
      const Vec3 rgb = analysis::ipfColor(Quat::FromTwoVectors(d, Vec3::UnitZ()));
      unsigned char c[3];
      for (int k = 0; k < 3; ++k) c[k] = static_cast<unsigned char>(std::clamp(std::lround(rgb[k] * 255), 0L, 255L));
      colors->InsertNextTypedTuple(c);
    }
  }
  vtkNew<vtkCellArray> triangles;
  auto index = [](int i, int j) { return static_cast<vtkIdType>(i * (kSteps + 1) + j); };
  for (int i = 0; i < kRays; ++i) {
    for (int j = 0; j < kSteps; ++j) {
      const vtkIdType a[3] = {index(i, j), index(i, j + 1), index(i + 1, j + 1)};
      const vtkIdType b[3] = {index(i, j), index(i + 1, j + 1), index(i + 1, j)};
      triangles->InsertNextCell(3, a);
      triangles->InsertNextCell(3, b);
    }
  }
  vtkNew<vtkPolyData> fill;
  fill->SetPoints(points);
  fill->SetPolys(triangles);
  fill->GetPointData()->SetScalars(colors);
  vtkNew<vtkPolyDataMapper2D> fill_mapper;
  fill_mapper->SetInputData(fill);
  fill_mapper->SetColorModeToDirectScalars();
  vtkNew<vtkActor2D> fill_actor;
  fill_actor->SetMapper(fill_mapper);
  renderer.AddActor2D(fill_actor);

  // The outline: [001] -> [101] -> arc -> [111] -> [001].
  vtkNew<vtkPoints> outline_points;
  vtkNew<vtkCellArray> outline_line;
  std::vector<vtkIdType> ids;
  auto add = [&](const Vec3& d) {
    const Eigen::Vector2d p = toPixel(d);
    ids.push_back(outline_points->InsertNextPoint(p.x(), p.y(), 0));
  };
  add(z001);
  for (int i = 0; i <= kRays; ++i) add(((1 - double(i) / kRays) * z101 + double(i) / kRays * z111).normalized());
  add(z001);
  outline_line->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
  vtkNew<vtkPolyData> outline;
  outline->SetPoints(outline_points);
  outline->SetLines(outline_line);
  vtkNew<vtkPolyDataMapper2D> outline_mapper;
  outline_mapper->SetInputData(outline);
  vtkNew<vtkActor2D> outline_actor;
  outline_actor->SetMapper(outline_mapper);
  outline_actor->GetProperty()->SetColor(0.15, 0.15, 0.15);
  outline_actor->GetProperty()->SetLineWidth(1.5);
  renderer.AddActor2D(outline_actor);

  const double gap = 0.5 * font_size;
  const Eigen::Vector2d p001 = toPixel(z001), p101 = toPixel(z101), p111 = toPixel(z111);
  addLabel(renderer, "001", p001.x() - gap, p001.y(), font_size, VTK_TEXT_RIGHT);
  addLabel(renderer, "101", p101.x() + gap, p101.y(), font_size, VTK_TEXT_LEFT);
  addLabel(renderer, "111", p111.x() + gap, p111.y() + gap, font_size, VTK_TEXT_LEFT);
  addLabel(renderer, "IPF-Z key", x0 + size / 2, p111.y() + 2.4 * font_size, font_size,
           VTK_TEXT_CENTERED);
}

}  // namespace cubepack::render
