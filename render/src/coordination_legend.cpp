#include "coordination_legend.hpp"

#include <vtkColorTransferFunction.h>
#include <vtkNew.h>
#include <vtkScalarBarActor.h>
#include <vtkTextProperty.h>
#include <vtkVariant.h>

#include <string>

namespace cubepack::render {

vtkSmartPointer<vtkLookupTable> coordinationColors(int max_cn) {
  // A rainbow with perceptually even steps (after Google's "Turbo"): neighbouring numbers stay distinguishable.
  vtkNew<vtkColorTransferFunction> ramp;
  ramp->AddRGBPoint(0.00, 0.19, 0.07, 0.23);
  ramp->AddRGBPoint(0.15, 0.27, 0.43, 0.93);
  ramp->AddRGBPoint(0.33, 0.11, 0.81, 0.84);
  ramp->AddRGBPoint(0.50, 0.46, 0.99, 0.36);
  ramp->AddRGBPoint(0.67, 0.93, 0.82, 0.23);
  ramp->AddRGBPoint(0.84, 0.96, 0.42, 0.09);
  ramp->AddRGBPoint(1.00, 0.48, 0.02, 0.01);
  auto table = vtkSmartPointer<vtkLookupTable>::New();
  table->IndexedLookupOn();
  table->SetNumberOfTableValues(max_cn + 1);
  for (int k = 0; k <= max_cn; ++k) {
    double rgb[3];
    ramp->GetColor(max_cn > 0 ? double(k) / max_cn : 0.0, rgb);
    table->SetTableValue(k, rgb[0], rgb[1], rgb[2], 1.0);
    table->SetAnnotation(vtkVariant(k), std::to_string(k));
  }
  table->SetNanColor(0.6, 0.6, 0.6, 1.0);
  return table;
}

void addCoordinationBar(vtkRenderer& renderer, vtkLookupTable& colors, int font_size) {
  vtkNew<vtkScalarBarActor> bar;
  bar->SetLookupTable(&colors);
  bar->SetTitle("CN");
  bar->SetDrawAnnotations(true);
  bar->SetDrawTickLabels(false);
  bar->SetAnnotationLeaderPadding(4);
  bar->SetOrientationToVertical();
  bar->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  bar->GetPositionCoordinate()->SetValue(0.87, 0.12);
  bar->SetWidth(0.11);
  bar->SetHeight(0.72);
  bar->SetUnconstrainedFontSize(true);
  for (vtkTextProperty* p : {bar->GetTitleTextProperty(), bar->GetAnnotationTextProperty()}) {
    p->SetColor(0.1, 0.1, 0.1);
    p->SetFontSize(font_size);
    p->ShadowOff();
    p->BoldOff();
    p->ItalicOff();
  }
  bar->GetTitleTextProperty()->BoldOn();
  renderer.AddActor2D(bar);
}

}  // namespace cubepack::render
