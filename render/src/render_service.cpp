#include "cubepack/render/render_service.hpp"

#include <vtkAutoInit.h>

#include <condition_variable>
#include <deque>
#include <exception>
#include <future>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "offscreen_window.hpp"

// Register the OpenGL implementations of VTK's rendering classes and FreeType text here, in the file every
// rendering program links: without it VTK's factories make abstract renderers and every image is black.
VTK_MODULE_INIT(vtkRenderingOpenGL2);
VTK_MODULE_INIT(vtkRenderingFreeType);
VTK_MODULE_INIT(vtkRenderingContextOpenGL2);

namespace cubepack::render {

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
