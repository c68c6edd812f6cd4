// HeadlessContext: an OpenGL 3.3 core context through EGL with no display and
// no surface. Order of attempts: Mesa's surfaceless platform, the device
// platform (first device), then eglGetDisplay(EGL_DEFAULT_DISPLAY), which
// honours EGL_PLATFORM.

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "vdt/core/environment_error.hpp"
#include "vdt/render/renderer.hpp"

namespace vdt::render {
namespace {

// Name of an EGL error code.
std::string egl_error_name(EGLint code) {
  switch (code) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CURRENT_SURFACE:
      return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_SURFACE:
      return "EGL_BAD_SURFACE";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_NATIVE_PIXMAP:
      return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW:
      return "EGL_BAD_NATIVE_WINDOW";
    case EGL_CONTEXT_LOST:
      return "EGL_CONTEXT_LOST";
    default:
      return "EGL error 0x" + [&] {
        char buffer[16];
        std::snprintf(buffer, sizeof buffer, "%04X", static_cast<unsigned>(code));
        return std::string(buffer);
      }();
  }
}

// Throws "EGL: <call> failed (<code>)" with the current EGL error.
[[noreturn]] void throw_egl_error(const std::string& call, const std::string& detail = "") {
  throw EnvironmentError("EGL: " + call + " failed (" + egl_error_name(eglGetError()) + ")" +
                         (detail.empty() ? "" : ": " + detail));
}

// True when the space-separated extension string lists `name`.
bool has_extension(const char* extensions, const char* name) {
  if (extensions == nullptr) {
    return false;
  }
  const std::size_t length = std::strlen(name);
  for (const char* p = extensions; (p = std::strstr(p, name)) != nullptr; p += length) {
    const bool starts = p == extensions || p[-1] == ' ';
    const bool ends = p[length] == ' ' || p[length] == '\0';
    if (starts && ends) {
      return true;
    }
  }
  return false;
}

// EGL displays are per process and shared by all contexts on them:
// eglTerminate would end every other HeadlessContext's context and unload the
// driver (whose next start costs an LLVM set-up). So a display, once
// initialised, stays so until the process ends; only contexts are destroyed.
// One attempt at a display: returns it initialised, or EGL_NO_DISPLAY with
// `failure` describing why.
EGLDisplay try_initialize(EGLDisplay display, const std::string& call, std::string& failure) {
  if (display == EGL_NO_DISPLAY) {
    failure += call + " gave EGL_NO_DISPLAY (" + egl_error_name(eglGetError()) + "); ";
    return EGL_NO_DISPLAY;
  }
  EGLint major = 0;
  EGLint minor = 0;
  if (eglInitialize(display, &major, &minor) != EGL_TRUE) {
    failure += "eglInitialize after " + call + " failed (" + egl_error_name(eglGetError()) + "); ";
    return EGL_NO_DISPLAY;
  }
  return display;
}

}  // namespace

struct HeadlessContext::State {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  std::string platform;
};

HeadlessContext::HeadlessContext() : state_(std::make_unique<State>()) {
  // Client extensions tell which platforms exist (NULL without EGL 1.5 / EXT_client_extensions).
  const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  std::string failure;
  EGLDisplay display = EGL_NO_DISPLAY;

  // 1. Mesa surfaceless: no window system and no device needed.
  if (has_extension(client_extensions, "EGL_MESA_platform_surfaceless")) {
    display = try_initialize(
        eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
        "eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA)", failure);
    state_->platform = "surfaceless";
  }
  // 2. The device platform: the first EGL device (a GPU, or Mesa's software device).
  if (display == EGL_NO_DISPLAY && has_extension(client_extensions, "EGL_EXT_platform_device") &&
      has_extension(client_extensions, "EGL_EXT_device_enumeration")) {
    EGLDeviceEXT devices[8];
    EGLint device_count = 0;
    if (eglQueryDevicesEXT(8, devices, &device_count) == EGL_TRUE && device_count > 0) {
      display =
          try_initialize(eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[0], nullptr),
                         "eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT)", failure);
      state_->platform = "device";
    }
  }
  // 3. Whatever the default display is (EGL_PLATFORM chooses it in Mesa).
  if (display == EGL_NO_DISPLAY) {
    display = try_initialize(eglGetDisplay(EGL_DEFAULT_DISPLAY),
                             "eglGetDisplay(EGL_DEFAULT_DISPLAY)", failure);
    state_->platform = "default";
  }
  if (display == EGL_NO_DISPLAY) {
    throw EnvironmentError("EGL: no display could be initialised: " + failure);
  }
  state_->display = display;

  // From here on, failures destroy the context again.
  try {
    if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
      throw_egl_error("eglBindAPI(EGL_OPENGL_API)");
    }
    const char* display_extensions = eglQueryString(display, EGL_EXTENSIONS);
    if (!has_extension(display_extensions, "EGL_KHR_surfaceless_context")) {
      throw EnvironmentError("EGL: the display lacks EGL_KHR_surfaceless_context");
    }

    // A config is needed unless EGL_KHR_no_config_context says otherwise.
    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!has_extension(display_extensions, "EGL_KHR_no_config_context")) {
      const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE,
                                          EGL_PBUFFER_BIT, EGL_NONE};
      EGLint config_count = 0;
      if (eglChooseConfig(display, config_attributes, &config, 1, &config_count) != EGL_TRUE) {
        throw_egl_error("eglChooseConfig");
      }
      if (config_count == 0) {
        throw EnvironmentError("EGL: eglChooseConfig found no OpenGL config");
      }
    }

    // OpenGL 3.3 core profile.
    const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                         3,
                                         EGL_CONTEXT_MINOR_VERSION,
                                         3,
                                         EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                         EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                         EGL_NONE};
    state_->context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attributes);
    if (state_->context == EGL_NO_CONTEXT) {
      throw_egl_error("eglCreateContext(OpenGL 3.3 core)");
    }
    make_current();
  } catch (...) {
    if (state_->context != EGL_NO_CONTEXT) {
      eglDestroyContext(display, state_->context);
    }
    throw;
  }
}

HeadlessContext::~HeadlessContext() {
  // Release the context only if it is ours and current on this thread.
  if (eglGetCurrentContext() == state_->context) {
    eglMakeCurrent(state_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  eglDestroyContext(state_->display, state_->context);
}

void HeadlessContext::make_current() {
  if (eglMakeCurrent(state_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, state_->context) !=
      EGL_TRUE) {
    throw_egl_error("eglMakeCurrent(surfaceless)");
  }
}

std::string HeadlessContext::description() const {
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(renderer ? renderer : "?") + " / " + (version ? version : "?");
}

const std::string& HeadlessContext::platform() const {
  return state_->platform;
}

}  // namespace vdt::render
