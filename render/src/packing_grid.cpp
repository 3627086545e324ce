#include "packing_grid.hpp"

#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>

#include "cubepack/analysis/bed_height.hpp"
#include "cubepack/analysis/body_geometry.hpp"
#include "cubepack/analysis/coordination.hpp"
#include "cubepack/analysis/ipf_color.hpp"
#include "cubepack/analysis/sampling_region.hpp"

namespace cubepack::render {

bool isBox(const ShapeTemplate& shape) {
  return shape.spec.type == ShapeSpec::Type::Cube || shape.spec.type == ShapeSpec::Type::Cuboid;
}

namespace {

constexpr double kDegreesPerRadian = 57.295779513082320876798;

/// The centre moved into the periodic cell [-w/2, w/2) x [-d/2, d/2); unchanged for walled containers.
Vec3 wrapped(const Vec3& p, const ContainerSpec& c) {
  if (c.type != ContainerSpec::Type::Periodic) return p;
  Vec3 q = p;
  q.x() -= c.width * std::floor(q.x() / c.width + 0.5);
  q.y() -= c.depth * std::floor(q.y() / c.depth + 0.5);
  return q;
}

}  // namespace

Vec3 drawnCentre(const Snapshot& snapshot, int b) { return wrapped(snapshot.position[b], snapshot.container); }

namespace {

template <class Array>
vtkSmartPointer<Array> cellArray(const char* name, int components, vtkIdType count) {
  auto a = vtkSmartPointer<Array>::New();
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(count);
  return a;
}

}  // namespace

vtkSmartPointer<vtkUnstructuredGrid> packingGrid(const Snapshot& snapshot, const PackingFrame& frame,
                                                 const std::vector<bool>* keep) {
  const int n = snapshot.bodyCount();
  const double a = analysis::lengthScale(snapshot);
  const analysis::SamplingRegion region =
      n > 0 ? analysis::samplingRegion(snapshot, analysis::bedHeight(snapshot, a).height, a) : analysis::SamplingRegion{};
  const analysis::Coordination cn = analysis::coordination(snapshot, region);

  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  auto radius = vtkSmartPointer<vtkDoubleArray>::New();
  radius->SetName(arrays::kRadius);
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  const vtkIdType cells = keep ? std::count(keep->begin(), keep->end(), true) : n;
  grid->Allocate(cells);

  auto id = cellArray<vtkIdTypeArray>(arrays::kBodyId, 1, cells);
  auto coordination = cellArray<vtkIntArray>(arrays::kCoordination, 1, cells);
  auto color = cellArray<vtkUnsignedCharArray>(arrays::kOrientationColor, 3, cells);
  auto angle = cellArray<vtkDoubleArray>(arrays::kAxisAngle, 1, cells);
  auto speed = cellArray<vtkDoubleArray>(arrays::kSpeed, 1, cells);
  auto in_region = cellArray<vtkUnsignedCharArray>(arrays::kInRegion, 1, cells);

  vtkIdType cell = 0;
  for (int b = 0; b < n; ++b) {
    if (keep && !(*keep)[b]) continue;
    const ShapeTemplate& shape = snapshot.shapes[snapshot.shape[b]];
    const Quat& q = snapshot.orientation[b];
    const Mat3 R = q.toRotationMatrix();
    const Vec3 centre = drawnCentre(snapshot, b);
    if (isBox(shape)) {
      // VTK's hexahedron order: the face z = -c/2 counter-clockwise seen from +z, then the face z = +c/2.
      const Vec3 h = shape.spec.sides / 2;
      static constexpr int kSigns[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                           {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
      vtkIdType corner[8];
      for (int k = 0; k < 8; ++k) {
        const Vec3 local(kSigns[k][0] * h.x(), kSigns[k][1] * h.y(), kSigns[k][2] * h.z());
        const Vec3 p = centre + R * (local - shape.shape_centre);
        corner[k] = points->InsertNextPoint(p.x(), p.y(), p.z());
        radius->InsertNextValue(0);
      }
      grid->InsertNextCell(VTK_HEXAHEDRON, 8, corner);
    } else {
      // Template sphere centres are in the principal frame, about the centre of mass.
      const Mat3 principal_to_world = R * shape.shape_to_principal.conjugate().toRotationMatrix();
      std::vector<vtkIdType> ids;
      for (std::size_t s = 0; s < shape.centres.size(); ++s) {
        const Vec3 p = centre + principal_to_world * shape.centres[s];
        ids.push_back(points->InsertNextPoint(p.x(), p.y(), p.z()));
        radius->InsertNextValue(shape.radii[s]);
      }
      grid->InsertNextCell(VTK_POLY_VERTEX, static_cast<vtkIdType>(ids.size()), ids.data());
    }
    id->SetValue(cell, b);
    coordination->SetValue(cell, cn.per_body[b]);
    const Vec3 rgb = analysis::ipfColor(q);
    for (int c = 0; c < 3; ++c)
      color->SetComponent(cell, c, std::clamp(std::lround(rgb[c] * 255.0), 0L, 255L));
    const double cos_nearest = std::min(1.0, R.row(2).cwiseAbs().maxCoeff());
    angle->SetValue(cell, std::acos(cos_nearest) * kDegreesPerRadian);
    speed->SetValue(cell, snapshot.velocity[b].norm());
    in_region->SetValue(cell, region.contains(snapshot.position[b]) ? 1 : 0);
    ++cell;
  }
  grid->SetPoints(points);
  grid->GetPointData()->AddArray(radius);
  for (vtkDataArray* array : std::initializer_list<vtkDataArray*>{id, coordination, color, angle, speed, in_region})
    grid->GetCellData()->AddArray(array);

  auto time = vtkSmartPointer<vtkDoubleArray>::New();
  time->SetName(arrays::kTime);
  time->InsertNextValue(frame.time);
  auto density = vtkSmartPointer<vtkDoubleArray>::New();
  density->SetName(arrays::kDensity);
  density->InsertNextValue(frame.density);
  auto phase = vtkSmartPointer<vtkStringArray>::New();
  phase->SetName(arrays::kPhase);
  phase->InsertNextValue(frame.phase);
  auto name = vtkSmartPointer<vtkStringArray>::New();
  name->SetName(arrays::kName);
  name->InsertNextValue(frame.name);
  grid->GetFieldData()->AddArray(time);
  grid->GetFieldData()->AddArray(density);
  grid->GetFieldData()->AddArray(phase);
  grid->GetFieldData()->AddArray(name);
  return grid;
}

}  // namespace cubepack::render
