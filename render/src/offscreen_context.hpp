#pragma once
// An OSMesa (software, llvmpipe) OpenGL context drawing into a buffer in memory: rendering with no X server.
#include <cstdint>
#include <vector>

struct osmesa_context;

namespace cubepack::render {

class OffscreenContext {
 public:
  /// A core-profile 3.2 context, RGBA with 24-bit depth and 8-bit stencil; throws std::runtime_error if Mesa
  /// cannot create one.
  OffscreenContext();
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  /// Make the context current on the calling thread, drawing into a buffer of `width` x `height` pixels.
  void makeCurrent(int width, int height);
  /// True when this context is the calling thread's current one.
  bool isCurrent() const;

 private:
  osmesa_context* context_ = nullptr;
  std::vector<std::uint8_t> buffer_;  ///< RGBA, width x height
  int width_ = 0;
  int height_ = 0;
};

}  // namespace cubepack::render
