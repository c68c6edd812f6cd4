#pragma once
/// OpenGL 3.3 core renderer of a DrawList, the headless EGL context it uses
/// without a display, and PNG output.
///
/// Threading and contexts: a Renderer holds GL objects of the context that was
/// current when it was built. Build it, use it and destroy it with that same
/// context current (a HeadlessContext, or the GUI's GLFW window).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "vdt/render/camera.hpp"
#include "vdt/render/draw_list.hpp"

namespace vdt::render {

/// An 8-bit RGBA picture: `rgba` holds width * height * 4 bytes, rows from
/// the top of the image to the bottom, pixels left to right, sRGB-encoded.
struct Image {
  int width = 0;                   ///< [pixels]
  int height = 0;                  ///< [pixels]
  std::vector<std::uint8_t> rgba;  ///< row-major, top row first, 4 bytes a pixel

  /// The 4 bytes of pixel (x, y), x from the left, y from the top. Asserts
  /// the pixel is inside the image.
  const std::uint8_t* pixel(int x, int y) const;
};

/// Writes `image` to `path` as a PNG (RGBA, 8 bits a channel). Throws
/// std::runtime_error naming the path when the file cannot be written or the
/// image is empty or inconsistent.
void write_png(const std::string& path, const Image& image);

/// An OpenGL 3.3 core context with no window and no display: EGL on Mesa's
/// surfaceless platform (EGL_MESA_platform_surfaceless), falling back to the
/// device platform and then to EGL_DEFAULT_DISPLAY. It has no default
/// framebuffer; the Renderer draws into its own framebuffer objects. Works
/// without a GPU or an X server (Mesa llvmpipe). The context is made current
/// on the constructing thread.
class HeadlessContext {
 public:
  /// Creates the context and makes it current. Throws std::runtime_error
  /// naming the EGL call and error code, e.g.
  /// "EGL: eglInitialize failed (EGL_NOT_INITIALIZED)".
  HeadlessContext();
  /// Releases and destroys the context. The EGL display, shared by all
  /// contexts of the process, stays initialised until the process ends.
  ~HeadlessContext();
  HeadlessContext(const HeadlessContext&) = delete;
  HeadlessContext& operator=(const HeadlessContext&) = delete;

  /// Makes this context current on the calling thread. Throws
  /// std::runtime_error on failure.
  void make_current();
  /// "GL_RENDERER / GL_VERSION" of the current context (this one unless
  /// another was made current since), e.g. "llvmpipe (LLVM 15.0.6, 256 bits) /
  /// 4.5 (Core Profile) Mesa 22.3.6".
  std::string description() const;
  /// Which EGL platform was used: "surfaceless", "device" or "default".
  const std::string& platform() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// A rectangle of a framebuffer [pixels], origin at its lower left corner
/// (OpenGL's convention).
struct Viewport {
  int x = 0;       ///< left edge, >= 0
  int y = 0;       ///< bottom edge, >= 0
  int width = 0;   ///< > 0
  int height = 0;  ///< > 0
};

/// Lighting and quality settings, fixed for a Renderer's life.
struct RenderOptions {
  int msaa_samples = 4;        ///< samples of the offscreen framebuffer; <= 1 disables MSAA
  int shadow_map_size = 2048;  ///< side of the key light's depth map [texels]; 0 disables shadows
  /// Shadow edges from 4 PCF taps (a tent over 4 x 4 texels) instead of 1
  /// (2 x 2 texels). The 4 taps cost a software rasteriser (llvmpipe) about
  /// as much as the rest of the frame; the teaching window turns them off.
  bool soft_shadows = true;
  /// Direction the key light shines in (from the light into the scene), in W;
  /// need not be unit length. Default: from above, behind-left of the
  /// front camera.
  Eigen::Vector3d light_direction_W{0.35, -0.45, -1.0};
  Rgba background{0.80f, 0.84f, 0.88f, 1.0f};  ///< clear colour (opaque)
  float key_strength = 0.85f;                  ///< key light intensity
  float fill_strength = 0.25f;     ///< fill light intensity (opposite the key, unshadowed)
  float ambient_strength = 0.30f;  ///< sky/ground ambient intensity
  Rgba highlight_color{1.0f, 0.75f, 0.1f, 1.0f};  ///< outline of highlighted solids
  float highlight_width_px = 3.0f;                ///< outline width outside the edge band [pixels]
  /// The inner band of every outline, between the solid and the outline's
  /// colour: near black, so the outline stands out against any solid colour
  /// (WCAG contrast >= 3:1 against every bundled object colour, tested in viz).
  Rgba outline_edge{0.03f, 0.03f, 0.04f, 1.0f};
  float outline_edge_px = 1.5f;  ///< width of the edge band [pixels]
};

/// Draws DrawLists with Blinn-Phong lighting (key + fill + hemispheric
/// ambient), shadow mapping of the key light with PCF, opaque items first and
/// translucent ones sorted back to front without depth writes. Unit shapes,
/// each DrawList mesh's vertices and the GL buffers are made once; drawing the same number of items again allocates
/// no GL buffers. The output is deterministic for a given driver.
class Renderer {
 public:
  /// Builds shaders, meshes and buffers in the current GL context. Throws
  /// std::invalid_argument for a zero or non-finite light direction, and
  /// std::runtime_error when there is no current context, the context is
  /// older than OpenGL 3.3, or a shader fails to build.
  explicit Renderer(RenderOptions options = {});
  /// Frees the GL objects; the building context must be current.
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Draws into the framebuffer bound for drawing when called (0 is the
  /// window), covering the viewport (0, 0, width, height) [pixels]; clears it
  /// first. Restores the bound framebuffers and viewport afterwards. Throws
  /// std::invalid_argument for a bad camera or size. A HeadlessContext has no
  /// window framebuffer: use render_to_image there.
  void render(const DrawList& list, const Camera& camera, int width, int height);
  /// Draws into `viewport` of the framebuffer bound for drawing; the aspect
  /// ratio is the viewport's. With `clear`, first clears that rectangle only
  /// (the scissor box) to options().background and depth 1. Without, the
  /// caller has done so: worth it when the viewport is part of a window,
  /// since a software rasteriser (llvmpipe) clears a whole framebuffer for
  /// free but a rectangle of it by drawing it. Restores the bound
  /// framebuffers, viewport, scissor box and scissor test afterwards. Throws
  /// std::invalid_argument for a bad camera, a non-positive size or a
  /// negative origin.
  void render(const DrawList& list, const Camera& camera, const Viewport& viewport,
              bool clear = true);

  /// Draws into an own offscreen framebuffer (multisampled as set in the
  /// options) and reads it back. Throws std::invalid_argument for a bad
  /// camera or size, std::runtime_error on a GL error.
  Image render_to_image(const DrawList& list, const Camera& camera, int width, int height);

  const RenderOptions& options() const { return options_; }

  /// Mesh geometries (DrawList::meshes) uploaded so far. A mesh's vertices
  /// go to the GPU when a list first shows it and stay there (then each
  /// frame sends only its pose and colour, as for a solid) until 120 frames
  /// in a row have not shown it.
  long meshes_uploaded() const;

 private:
  struct Gpu;
  RenderOptions options_;
  std::unique_ptr<Gpu> gpu_;
};

}  // namespace vdt::render
