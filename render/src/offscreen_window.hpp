#pragma once
// The render window of the rendering thread (render_service.cpp): VTK draws in it, on an OSMesa context that
// the window owns and makes current itself, so that VTK never opens a display or a context of its own.
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "offscreen_context.hpp"

namespace cubepack::render {

/// The render window on the OSMesa context: VTK draws, the context belongs to us.
class OffscreenWindow {
 public:
  OffscreenWindow() {
    window_->SetOwnContext(false);
    window_->SetReadyForRendering(true);
    window_->SetIsDirect(true);
    window_->SetSupportsOpenGL(true);
    window_->SetFrameBlitModeToNoBlit();
    window_->SetMultiSamples(0);
    make_current_->SetClientData(this);
    make_current_->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
      auto* w = static_cast<OffscreenWindow*>(self);
      w->context_.makeCurrent(w->width_, w->height_);
    });
    is_current_->SetClientData(this);
    is_current_->SetCallback([](vtkObject*, unsigned long, void* self, void* answer) {
      *static_cast<bool*>(answer) = static_cast<OffscreenWindow*>(self)->context_.isCurrent();
    });
    window_->AddObserver(vtkCommand::WindowMakeCurrentEvent, make_current_);
    window_->AddObserver(vtkCommand::WindowIsCurrentEvent, is_current_);
  }

  std::vector<std::uint8_t> draw(int width, int height, const std::function<void(vtkRenderWindow&)>& compose) {
    if (width < 1 || height < 1 || width > 16384 || height > 16384)
      throw std::invalid_argument("image size " + std::to_string(width) + " x " + std::to_string(height) +
                                  " is outside 1 .. 16384 pixels");
    width_ = width;
    height_ = height;
    context_.makeCurrent(width, height);
    window_->SetSize(width, height);
    if (!initialised_) {
      window_->OpenGLInit();
      initialised_ = true;
    }
    // Whatever happens, leave the window empty for the next image.
    struct Clear {
      vtkGenericOpenGLRenderWindow* window;
      ~Clear() {
        vtkRendererCollection* renderers = window->GetRenderers();
        while (renderers->GetNumberOfItems() > 0)
          window->RemoveRenderer(vtkRenderer::SafeDownCast(renderers->GetItemAsObject(0)));
      }
    } clear{window_};
    compose(*window_);
    window_->Render();

    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(window_);
    grab->ShouldRerenderOff();
    grab->ReadFrontBufferOff();
    grab->SetInputBufferTypeToRGB();
    grab->Update();
    vtkNew<vtkPNGWriter> png;
    png->WriteToMemoryOn();
    png->SetCompressionLevel(6);
    png->SetInputConnection(grab->GetOutputPort());
    png->Write();
    vtkUnsignedCharArray* bytes = png->GetResult();
    if (!bytes || bytes->GetNumberOfValues() == 0) throw std::runtime_error("PNG encoding produced no data");
    const std::uint8_t* first = bytes->GetPointer(0);
    return std::vector<std::uint8_t>(first, first + bytes->GetNumberOfValues());
  }

 private:
  OffscreenContext context_;
  vtkNew<vtkGenericOpenGLRenderWindow> window_;
  vtkNew<vtkCallbackCommand> make_current_;
  vtkNew<vtkCallbackCommand> is_current_;
  int width_ = 1;
  int height_ = 1;
  bool initialised_ = false;
};

}  // namespace cubepack::render
