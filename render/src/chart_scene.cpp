#include "chart_scene.hpp"

#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkNew.h>

namespace cubepack::render {

void showLaidOut(vtkChartXY& chart, vtkRenderer& renderer, vtkRenderWindow& window) {
  vtkNew<vtkContextScene> scene;
  scene->AddItem(&chart);
  vtkNew<vtkContextActor> actor;
  actor->SetScene(scene);
  scene->SetRenderer(&renderer);
  renderer.AddActor(actor);
  window.Render();
}

}  // namespace cubepack::render
