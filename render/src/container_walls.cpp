#include "container_walls.hpp"

#include <vtkActor.h>
#include <vtkCubeSource.h>
#include <vtkCylinderSource.h>
#include <vtkNew.h>
#include <vtkOutlineSource.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkTransform.h>

namespace cubepack::render {

namespace {

void addSurface(vtkRenderer& renderer, vtkAlgorithm& source, vtkTransform* transform, double grey, bool cull_front) {
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(source.GetOutputPort());
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  if (transform) actor->SetUserTransform(transform);
  vtkProperty* p = actor->GetProperty();
  p->SetColor(grey, grey, grey + 0.03);
  p->SetAmbient(0.35);
  p->SetDiffuse(0.65);
  p->SetSpecular(0);
  if (cull_front) p->FrontfaceCullingOn();
  renderer.AddActor(actor);
}

}  // namespace

void addContainer(vtkRenderer& renderer, const ContainerSpec& c, const Vec3& offset, double height, bool walls) {
  const double floor = c.floor_z + offset.z();
  const double thickness = 1e-4 * (c.type == ContainerSpec::Type::Cylinder ? c.diameter : c.width);
  const double floor_x = c.type == ContainerSpec::Type::Cylinder ? c.diameter : c.width;
  const double floor_y = c.type == ContainerSpec::Type::Cylinder ? c.diameter : c.depth;

  if (c.type == ContainerSpec::Type::Cylinder) {
    // vtkCylinderSource stands along y; turned to stand along z.
    vtkNew<vtkCylinderSource> cylinder;
    cylinder->SetRadius(c.diameter / 2);
    cylinder->SetHeight(height);
    cylinder->SetResolution(96);
    cylinder->SetCapping(true);
    vtkNew<vtkTransform> place;
    place->Translate(offset.x(), offset.y(), floor + height / 2);
    place->RotateX(90);
    if (walls) {
      addSurface(renderer, *cylinder, place, 0.86, true);
    } else {
      // Only the floor: a flat cylinder.
      vtkNew<vtkCylinderSource> disc;
      disc->SetRadius(c.diameter / 2);
      disc->SetHeight(thickness);
      disc->SetResolution(96);
      vtkNew<vtkTransform> lay;
      lay->Translate(offset.x(), offset.y(), floor - thickness / 2);
      lay->RotateX(90);
      addSurface(renderer, *disc, lay, 0.86, false);
    }
    return;
  }

  vtkNew<vtkCubeSource> floor_slab;
  floor_slab->SetBounds(offset.x() - floor_x / 2, offset.x() + floor_x / 2, offset.y() - floor_y / 2,
                        offset.y() + floor_y / 2, floor - thickness, floor);
  if (c.type == ContainerSpec::Type::Box && walls) {
    vtkNew<vtkCubeSource> box;
    box->SetBounds(offset.x() - c.width / 2, offset.x() + c.width / 2, offset.y() - c.depth / 2,
                   offset.y() + c.depth / 2, floor, floor + height);
    addSurface(renderer, *box, nullptr, 0.86, true);
    return;
  }
  addSurface(renderer, *floor_slab, nullptr, 0.86, false);
  if (c.type == ContainerSpec::Type::Periodic && walls) {
    // A periodic cell has no walls: its outline marks where the images repeat.
    vtkNew<vtkOutlineSource> cell;
    cell->SetBounds(offset.x() - c.width / 2, offset.x() + c.width / 2, offset.y() - c.depth / 2,
                    offset.y() + c.depth / 2, floor, floor + height);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputConnection(cell->GetOutputPort());
    vtkNew<vtkActor> actor;
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(0.45, 0.45, 0.5);
    actor->GetProperty()->SetLineWidth(1.5);
    actor->GetProperty()->LightingOff();
    renderer.AddActor(actor);
  }
}

}  // namespace cubepack::render
