#pragma once
// The one place in a process where VTK draws: a render thread that owns a long-lived off-screen OpenGL context
// (OSMesa, no X server) and one render window, and draws one image at a time for callers on any thread.
//
// VTK must not render from two threads at once and an OpenGL context is current on one thread only, so every
// image is drawn on this thread, in the order asked for.
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

class vtkRenderWindow;

namespace cubepack::render {

class RenderService {
 public:
  /// The process's service, started on first use. It lives until the process ends (never destroyed, so no
  /// caller can outlive it; the operating system reclaims the context).
  static RenderService& shared();

  /// Draw a `width` x `height` image and return it PNG-encoded. `compose` runs on the render thread and adds
  /// renderers (with their actors) to the window; they are removed again afterwards. Blocks until done;
  /// rethrows what `compose` or the drawing threw (std::runtime_error when OpenGL is unavailable).
  std::vector<std::uint8_t> renderPng(int width, int height, const std::function<void(vtkRenderWindow& window)>& compose);

  RenderService(const RenderService&) = delete;
  RenderService& operator=(const RenderService&) = delete;

 private:
  RenderService();
  ~RenderService();
  struct Thread;
  std::unique_ptr<Thread> thread_;
};

}  // namespace cubepack::render
