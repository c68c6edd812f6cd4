#pragma once
// Whether some OpenGL context is current (internal to vdt_render).

namespace vdt::render::internal {

/// True when an EGL or a GLX context is current on the calling thread.
/// libepoxy aborts on the first GL call without one, so the Renderer asks first.
bool has_current_gl_context();

}  // namespace vdt::render::internal
