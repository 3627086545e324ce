// GLX entry points for GLEW, which VTK's OpenGL2 module uses to load OpenGL functions. GLEW asks GLX for a
// display and for function pointers; with no X server the real libGLX has neither, and loading would fail or
// bind functions of a context that is not current. These definitions, linked into every executable that
// renders, come first in symbol lookup and hand GLEW the functions of the current OSMesa context instead.
#include <GL/osmesa.h>

#include <cstring>

extern "C" {

using GlxProc = void (*)();

namespace {
// GLEW only checks that a display exists; it never dereferences it.
char dummy_display[64];
}  // namespace

void* glXGetCurrentDisplay() { return dummy_display; }

GlxProc glXGetProcAddressARB(const unsigned char* name) {
  const char* text = reinterpret_cast<const char*>(name);
  if (std::strcmp(text, "glXGetCurrentDisplay") == 0) return reinterpret_cast<GlxProc>(&glXGetCurrentDisplay);
  // Other GLX extensions do not exist here: GLEW must see them as absent.
  if (std::strncmp(text, "glX", 3) == 0) return nullptr;
  return reinterpret_cast<GlxProc>(OSMesaGetProcAddress(text));
}

GlxProc glXGetProcAddress(const unsigned char* name) { return glXGetProcAddressARB(name); }

int glXQueryVersion(void* /*display*/, int* major, int* minor) {
  if (major) *major = 1;
  if (minor) *minor = 4;
  return 1;
}

const char* glXGetClientString(void* /*display*/, int /*name*/) { return ""; }

}  // extern "C"
