#include "cubepack/render/render_service.hpp"

#include <vtkAutoInit.h>
#include <vtkCallbackCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <condition_variable>
#include <deque>
#include <exception>
#include <future>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "offscreen_context.hpp"

// Register the OpenGL implementations of VTK's rendering classes and FreeType text here, in the file every
// rendering program links: without it VTK's factories make abstract renderers and every image is black.
VTK_MODULE_INIT(vtkRenderingOpenGL2);
VTK_MODULE_INIT(vtkRenderingFreeType);
VTK_MODULE_INIT(vtkRenderingContextOpenGL2);

namespace cubepack::render {

namespace {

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

}  // namespace

struct RenderService::Thread {
  std::mutex mutex;
  std::condition_variable wake;
  std::deque<std::packaged_task<void(OffscreenWindow*)>> tasks;
  std::exception_ptr failure;  ///< why the window could not be made, if it could not
  std::thread worker;

  Thread() : worker([this] { loop(); }) {}

  void loop() {
    // Created here: the window's OpenGL resources belong to this thread's current context.
    std::unique_ptr<OffscreenWindow> window;
    try {
      window = std::make_unique<OffscreenWindow>();
    } catch (...) {
      std::lock_guard lock(mutex);
      failure = std::current_exception();
    }
    for (;;) {
      std::packaged_task<void(OffscreenWindow*)> task;
      {
        std::unique_lock lock(mutex);
        wake.wait(lock, [this] { return !tasks.empty(); });
        task = std::move(tasks.front());
        tasks.pop_front();
      }
      task(window.get());
    }
  }
};

RenderService::RenderService() : thread_(std::make_unique<Thread>()) {}
RenderService::~RenderService() = default;

RenderService& RenderService::shared() {
  static RenderService* service = new RenderService();
  return *service;
}

std::vector<std::uint8_t> RenderService::renderPng(int width, int height,
                                                   const std::function<void(vtkRenderWindow&)>& compose) {
  std::vector<std::uint8_t> png;
  std::packaged_task<void(OffscreenWindow*)> task(
      [&](OffscreenWindow* window) {
        if (!window) {
          std::lock_guard lock(thread_->mutex);
          std::rethrow_exception(thread_->failure);
        }
        png = window->draw(width, height, compose);
      });
  std::future<void> done = task.get_future();
  {
    std::lock_guard lock(thread_->mutex);
    thread_->tasks.push_back(std::move(task));
  }
  thread_->wake.notify_one();
  done.get();
  return png;
}

}  // namespace cubepack::render
