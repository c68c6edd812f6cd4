// Kept apart from the Eigen code: <epoxy/glx.h> pulls in Xlib, whose macros
// (Success, None, Status) clash with Eigen's names.

#include "vdt/render/current_context.hpp"

#include <epoxy/egl.h>
#include <epoxy/glx.h>

namespace vdt::render::internal {

bool has_current_gl_context() {
  // EGL first (headless and Wayland), then GLX (GLFW on X11).
  if (epoxy_has_egl() && eglGetCurrentContext() != EGL_NO_CONTEXT) {
    return true;
  }
  return glXGetCurrentContext() != nullptr;
}

}  // namespace vdt::render::internal
