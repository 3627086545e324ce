#include "offscreen_context.hpp"

#include <GL/osmesa.h>

#include <stdexcept>
#include <string>

namespace cubepack::render {

OffscreenContext::OffscreenContext() {
  const int attributes[] = {OSMESA_FORMAT,         OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,     24,
                            OSMESA_STENCIL_BITS,   8,
                            OSMESA_ACCUM_BITS,     0,
                            OSMESA_PROFILE,        OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION, 3,
                            OSMESA_CONTEXT_MINOR_VERSION, 2,
                            0};
  context_ = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!context_) throw std::runtime_error("OSMesa: cannot create an OpenGL 3.2 core context");
}

OffscreenContext::~OffscreenContext() {
  if (context_) OSMesaDestroyContext(context_);
}

void OffscreenContext::makeCurrent(int width, int height) {
  if (width != width_ || height != height_) {
    buffer_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, 0);
    width_ = width;
    height_ = height;
  }
  if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width, height))
    throw std::runtime_error("OSMesa: cannot make the context current at " + std::to_string(width) + " x " +
                             std::to_string(height));
}

bool OffscreenContext::isCurrent() const { return context_ != nullptr && OSMesaGetCurrentContext() == context_; }

}  // namespace cubepack::render
