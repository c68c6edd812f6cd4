#include "vdt/render/renderer.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/stb_png_reader.hpp"
#include "vdt/core/pose.hpp"
#include "vdt/core/units.hpp"

namespace vdt::render {
namespace {

constexpr int kWidth = 320;
constexpr int kHeight = 240;
const Rgba kRed{0.85f, 0.1f, 0.08f, 1.0f};
const Rgba kBlue{0.1f, 0.2f, 0.9f, 1.0f};

// One headless context and renderer for the whole suite.
class RendererTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    context_ = new HeadlessContext();
    renderer_ = new Renderer();
  }
  static void TearDownTestSuite() {
    delete renderer_;
    delete context_;
    renderer_ = nullptr;
    context_ = nullptr;
  }

  // A grey table with a red 0.2 m cube standing on it at the origin.
  static DrawList box_on_table(bool with_box = true) {
    DrawList list;
    list.table = TablePlane{};
    if (with_box) {
      list.add_box(make_pose(Eigen::Vector3d(0.0, 0.0, 0.1)), Eigen::Vector3d::Constant(0.2), kRed);
    }
    return list;
  }
  // Looking from the front-left and above (-Y side) at the cube.
  static Camera camera() {
    Camera camera;
    camera.eye = Eigen::Vector3d(-0.2, -1.0, 0.7);
    camera.target = Eigen::Vector3d(0.0, 0.0, 0.1);
    return camera;
  }
  // Pixel of the W point p_WQ, which must be in view.
  static const std::uint8_t* pixel_at(const Image& image, const Eigen::Vector3d& p_WQ) {
    const auto pixel = camera().project_to_pixel(p_WQ, image.width, image.height);
    EXPECT_TRUE(pixel.has_value());
    const int x = std::clamp(static_cast<int>(pixel->x()), 0, image.width - 1);
    const int y = std::clamp(static_cast<int>(pixel->y()), 0, image.height - 1);
    return image.pixel(x, y);
  }
  static int luminance(const std::uint8_t* p) {
    return (299 * p[0] + 587 * p[1] + 114 * p[2]) / 1000;
  }

  static HeadlessContext* context_;
  static Renderer* renderer_;
};
HeadlessContext* RendererTest::context_ = nullptr;
Renderer* RendererTest::renderer_ = nullptr;

TEST_F(RendererTest, ContextIsSoftwareOrGpuOpenGl33) {
  EXPECT_FALSE(context_->description().empty());
  EXPECT_GE(epoxy_gl_version(), 33);
  std::printf("headless context: %s, platform %s\n", context_->description().c_str(),
              context_->platform().c_str());
}

TEST_F(RendererTest, RedBoxOnGreyTable) {
  const Image image = renderer_->render_to_image(box_on_table(), camera(), kWidth, kHeight);
  ASSERT_EQ(image.width, kWidth);
  ASSERT_EQ(image.height, kHeight);
  ASSERT_EQ(image.rgba.size(), static_cast<std::size_t>(kWidth * kHeight * 4));

  // The box's centre and the middle of its top face are red.
  for (const Eigen::Vector3d& p_WQ :
       {Eigen::Vector3d(0.0, 0.0, 0.1), Eigen::Vector3d(0.0, 0.0, 0.2)}) {
    const std::uint8_t* p = pixel_at(image, p_WQ);
    EXPECT_GT(p[0], 100) << "at " << p_WQ.transpose();
    EXPECT_GT(p[0], 2 * p[1]);
    EXPECT_GT(p[0], 2 * p[2]);
    EXPECT_EQ(p[3], 255);
  }
  // The top corners are the background, exactly the clear colour.
  const Rgba& background = renderer_->options().background;
  for (const int x : {0, kWidth - 1}) {
    const std::uint8_t* p = image.pixel(x, 0);
    EXPECT_NEAR(p[0], background.r * 255.0f, 1.0);
    EXPECT_NEAR(p[1], background.g * 255.0f, 1.0);
    EXPECT_NEAR(p[2], background.b * 255.0f, 1.0);
  }
  // The bottom corners are the grey table: grey and not the background.
  for (const int x : {0, kWidth - 1}) {
    const std::uint8_t* p = image.pixel(x, kHeight - 1);
    EXPECT_LT(std::abs(p[0] - p[2]), 30);
    EXPECT_NE(p[2], static_cast<int>(background.b * 255.0f + 0.5f));
  }
  // Not blank, not uniform: many distinct colours.
  std::set<std::uint32_t> colours;
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
    colours.insert(image.rgba[i] | image.rgba[i + 1] << 8 | image.rgba[i + 2] << 16);
  }
  EXPECT_GT(colours.size(), 100u);
}

TEST_F(RendererTest, BoxShadowDarkensTheTable) {
  // A point on the table where the light, passing near the middle of the
  // top face, lands; it lies in front of the box as seen by the camera.
  const Eigen::Vector3d light_W = renderer_->options().light_direction_W.normalized();
  const Eigen::Vector3d p_WTop(0.03, -0.08, 0.2);
  const Eigen::Vector3d p_WShadow = p_WTop + (-p_WTop.z() / light_W.z()) * light_W;
  ASSERT_LT(p_WShadow.y(), -0.11);  // not under the box

  const Image with_box = renderer_->render_to_image(box_on_table(true), camera(), kWidth, kHeight);
  const Image without = renderer_->render_to_image(box_on_table(false), camera(), kWidth, kHeight);
  const int shadowed = luminance(pixel_at(with_box, p_WShadow));
  const int lit = luminance(pixel_at(without, p_WShadow));
  EXPECT_LT(shadowed, 0.75 * lit) << "shadowed " << shadowed << " lit " << lit;
  // Far from the box the table is the same with or without it.
  const Eigen::Vector3d p_WAway(-0.5, -0.3, 0.0);
  EXPECT_NEAR(luminance(pixel_at(with_box, p_WAway)), luminance(pixel_at(without, p_WAway)), 2);

  // With the shadow map off the same spot is lit.
  RenderOptions options;
  options.shadow_map_size = 0;
  Renderer unshadowed(options);
  const Image no_shadow = unshadowed.render_to_image(box_on_table(true), camera(), kWidth, kHeight);
  EXPECT_NEAR(luminance(pixel_at(no_shadow, p_WShadow)), lit, 3);

  // The window's one-tap shadows darken the same spot as the soft ones.
  RenderOptions hard;
  hard.soft_shadows = false;
  Renderer one_tap(hard);
  const Image hard_shadow = one_tap.render_to_image(box_on_table(true), camera(), kWidth, kHeight);
  EXPECT_LT(luminance(pixel_at(hard_shadow, p_WShadow)), 0.75 * lit);
  EXPECT_NEAR(luminance(pixel_at(hard_shadow, p_WShadow)), shadowed, 8);
}

TEST_F(RendererTest, TableGridLinesShowAndAZeroSpacingHidesThem) {
  // Along a row of pixels across the table, the grid's lines make the
  // luminance vary; with grid_spacing 0 the row is one plain colour. (llvmpipe
  // also gives a plain table when the 0 reaches the shader, where dividing by
  // it is undefined, so this does not prove the renderer's guard against it.)
  const auto row_spread = [&](double spacing) {
    DrawList list = box_on_table(false);
    list.table->grid_spacing = spacing;
    const Image image = renderer_->render_to_image(list, camera(), kWidth, kHeight);
    const int y = kHeight * 3 / 4;
    int lo = 255, hi = 0;
    for (int x = kWidth / 4; x < kWidth * 3 / 4; ++x) {
      lo = std::min(lo, luminance(image.pixel(x, y)));
      hi = std::max(hi, luminance(image.pixel(x, y)));
    }
    EXPECT_GT(lo, 40) << "spacing " << spacing;
    return hi - lo;
  };
  EXPECT_GT(row_spread(0.05), 6);
  EXPECT_LE(row_spread(0.0), 2);
}

TEST_F(RendererTest, TranslucentItemsDoNotHideOpaqueOnesBehind) {
  // A translucent blue box between the camera and the red one.
  DrawList list = box_on_table();
  const Eigen::Vector3d p_WNear = 0.6 * camera().eye + 0.4 * Eigen::Vector3d(0.0, 0.0, 0.1);
  list.add_box(make_pose(p_WNear), Eigen::Vector3d::Constant(0.1), Rgba{0.1f, 0.2f, 0.9f, 0.35f});
  const Image image = renderer_->render_to_image(list, camera(), kWidth, kHeight);
  const std::uint8_t* p = pixel_at(image, Eigen::Vector3d(0.0, 0.0, 0.1));
  EXPECT_GT(p[0], p[2]) << "red shows through: " << int(p[0]) << " " << int(p[1]) << " "
                        << int(p[2]);
  EXPECT_GT(p[0], 70);
  // ...but is tinted by it.
  const Image plain = renderer_->render_to_image(box_on_table(), camera(), kWidth, kHeight);
  const std::uint8_t* q = pixel_at(plain, Eigen::Vector3d(0.0, 0.0, 0.1));
  EXPECT_GT(p[2], q[2]);

  // Listing the translucent box first gives the same picture.
  DrawList reordered;
  reordered.table = list.table;
  reordered.solids = {list.solids[1], list.solids[0]};
  const Image again = renderer_->render_to_image(reordered, camera(), kWidth, kHeight);
  EXPECT_EQ(again.rgba, image.rgba);

  // An opaque box in front does hide the red one.
  list.solids[1].color.a = 1.0f;
  const Image hidden = renderer_->render_to_image(list, camera(), kWidth, kHeight);
  const std::uint8_t* h = pixel_at(hidden, Eigen::Vector3d(0.0, 0.0, 0.1));
  EXPECT_GT(h[2], h[0]);
}

TEST_F(RendererTest, SameListGivesIdenticalBytes) {
  DrawList list = box_on_table();
  list.add_cylinder(make_pose(Eigen::Vector3d(0.3, 0.1, 0.15), rot_x(0.3)), 0.05, 0.3, kBlue);
  list.add_sphere(Eigen::Vector3d(-0.3, 0.2, 0.1), 0.1, Rgba{0.2f, 0.8f, 0.2f, 1.0f});
  list.add_box(make_pose(Eigen::Vector3d(0.0, 0.3, 0.1)), Eigen::Vector3d(0.3, 0.2, 0.2),
               Rgba{1.0f, 1.0f, 0.0f, 0.3f});
  list.add_line(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, 0.0, 0.5), 3.0f, kBlue);
  const Image first = renderer_->render_to_image(list, camera(), kWidth, kHeight);
  // Something else in between must not leak into the next frame.
  renderer_->render_to_image(box_on_table(false), camera(), 100, 80);
  const Image second = renderer_->render_to_image(list, camera(), kWidth, kHeight);
  EXPECT_EQ(first.rgba, second.rgba);
}

TEST_F(RendererTest, LinesAreDrawnWithTheirWidth) {
  DrawList list;
  // A green line across the view behind the box, 8 px wide.
  const Eigen::Vector3d a(-2.0, 0.5, 0.3);
  const Eigen::Vector3d b(2.0, 0.5, 0.3);
  list.add_line(a, b, 8.0f, Rgba{0.0f, 1.0f, 0.0f, 1.0f});
  const Image image = renderer_->render_to_image(list, camera(), kWidth, kHeight);
  const auto mid = camera().project_to_pixel(0.5 * (a + b), kWidth, kHeight);
  ASSERT_TRUE(mid && mid->y() > 5 && mid->y() < kHeight - 5);
  const int x = static_cast<int>(mid->x());
  const int y = static_cast<int>(mid->y());
  EXPECT_EQ(image.pixel(x, y)[1], 255);
  EXPECT_LT(image.pixel(x, y)[0], 5);
  // 3 px off the centre line is still inside, 7 px off is outside.
  EXPECT_GT(image.pixel(x, y - 3)[1], 250);
  EXPECT_LT(image.pixel(x, y - 7)[1], 230);
}

TEST_F(RendererTest, HighlightDrawsAnOutline) {
  DrawList list = box_on_table();
  const Image plain = renderer_->render_to_image(list, camera(), kWidth, kHeight);
  list.solids[0].highlight = true;
  const Image outlined = renderer_->render_to_image(list, camera(), kWidth, kHeight);
  // Count pixels of the highlight colour (orange-yellow).
  const auto count = [](const Image& image) {
    int n = 0;
    for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
      n += image.rgba[i] > 230 && image.rgba[i + 1] > 160 && image.rgba[i + 2] < 60;
    }
    return n;
  };
  EXPECT_EQ(count(plain), 0);
  EXPECT_GT(count(outlined), 200);
  // The inside of the box is unchanged.
  EXPECT_EQ(pixel_at(outlined, Eigen::Vector3d(0, 0, 0.1))[0],
            pixel_at(plain, Eigen::Vector3d(0, 0, 0.1))[0]);
}

TEST_F(RendererTest, AnOutlineColourIsDrawnOutsideANearBlackEdgeBand) {
  DrawList list = box_on_table();
  const Image plain = renderer_->render_to_image(list, camera(), kWidth, kHeight);
  list.solids[0].outline = {0.2f, 0.9f, 1.0f, 1.0f};  // cyan
  EXPECT_TRUE(list.solids[0].outlined());
  const Image outlined = renderer_->render_to_image(list, camera(), kWidth, kHeight);
  const auto count = [](const Image& image, auto&& is) {
    int n = 0;
    for (std::size_t i = 0; i < image.rgba.size(); i += 4)
      n += is(&image.rgba[i]);
    return n;
  };
  const auto cyan = [](const std::uint8_t* p) { return p[0] < 80 && p[1] > 200 && p[2] > 230; };
  const auto edge = [](const std::uint8_t* p) { return p[0] < 40 && p[1] < 40 && p[2] < 40; };
  EXPECT_EQ(count(plain, cyan), 0);
  EXPECT_EQ(count(plain, edge), 0);
  EXPECT_GT(count(outlined, cyan), 200);
  EXPECT_GT(count(outlined, edge), 50);  // a band 1.5 px wide (MSAA blends its sides)
  // The outline's colour wins over the highlight colour.
  list.solids[0].highlight = true;
  const Image both = renderer_->render_to_image(list, camera(), kWidth, kHeight);
  EXPECT_GT(count(both, cyan), 200);
  EXPECT_EQ(pixel_at(both, Eigen::Vector3d(0, 0, 0.1))[0],
            pixel_at(plain, Eigen::Vector3d(0, 0, 0.1))[0]);
}

// An RGBA8 + depth framebuffer of the suite's size, bound; deleted with the object.
struct TestFramebuffer {
  GLuint framebuffer = 0, color = 0, depth = 0;
  TestFramebuffer() {
    glGenFramebuffers(1, &framebuffer);
    glGenRenderbuffers(1, &color);
    glGenRenderbuffers(1, &depth);
    glBindRenderbuffer(GL_RENDERBUFFER, color);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, kWidth, kHeight);
    glBindRenderbuffer(GL_RENDERBUFFER, depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, kWidth, kHeight);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
  }
  ~TestFramebuffer() {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteFramebuffers(1, &framebuffer);
    glDeleteRenderbuffers(1, &color);
    glDeleteRenderbuffers(1, &depth);
  }
  // The pixels, bottom row first (as glReadPixels gives them).
  std::vector<std::uint8_t> read() const {
    std::vector<std::uint8_t> pixels(static_cast<std::size_t>(kWidth * kHeight * 4));
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, kWidth, kHeight, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
    return pixels;
  }
};

TEST_F(RendererTest, RendersIntoTheCurrentFramebufferLikeIntoAnImage) {
  // Without MSAA the offscreen image and a caller's framebuffer get the same pixels.
  RenderOptions options;
  options.msaa_samples = 1;
  Renderer renderer(options);
  const DrawList list = box_on_table();
  const Image image = renderer.render_to_image(list, camera(), kWidth, kHeight);

  std::vector<std::uint8_t> pixels;
  {
    TestFramebuffer target;
    ASSERT_EQ(glCheckFramebufferStatus(GL_FRAMEBUFFER), GL_FRAMEBUFFER_COMPLETE);
    glViewport(0, 0, 7, 5);
    renderer.render(list, camera(), kWidth, kHeight);

    // The renderer leaves the caller's framebuffer and viewport bound.
    GLint bound = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &bound);
    EXPECT_EQ(static_cast<GLuint>(bound), target.framebuffer);
    GLint viewport[4] = {};
    glGetIntegerv(GL_VIEWPORT, viewport);
    EXPECT_EQ(viewport[2], 7);
    EXPECT_EQ(viewport[3], 5);
    pixels = target.read();
  }
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
  // glReadPixels gives the bottom row first.
  int differing_rows = 0;
  for (int y = 0; y < kHeight; ++y) {
    differing_rows +=
        !std::equal(image.pixel(0, y), image.pixel(0, y) + kWidth * 4,
                    pixels.data() + static_cast<std::size_t>(kHeight - 1 - y) * kWidth * 4);
  }
  EXPECT_EQ(differing_rows, 0);
}

TEST_F(RendererTest, RendersIntoAViewportAndLeavesTheRestOfTheFramebuffer) {
  RenderOptions options;
  options.msaa_samples = 1;
  Renderer renderer(options);
  const DrawList list = box_on_table();
  // The left 200 columns of the framebuffer, as the window's view left of its sidebar.
  const Viewport view{0, 0, 200, kHeight};
  const Image expected = renderer.render_to_image(list, camera(), view.width, view.height);

  TestFramebuffer target;
  ASSERT_EQ(glCheckFramebufferStatus(GL_FRAMEBUFFER), GL_FRAMEBUFFER_COMPLETE);
  const auto clear_to = [](float r, float g, float b) {
    glDisable(GL_SCISSOR_TEST);
    glClearColor(r, g, b, 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  };
  const auto at = [](const std::vector<std::uint8_t>& pixels, int x, int y_from_top) {
    return pixels.data() + (static_cast<std::size_t>(kHeight - 1 - y_from_top) * kWidth + x) * 4;
  };
  // The view's pixels equal an image of the view's size.
  const auto view_matches = [&](const std::vector<std::uint8_t>& pixels) {
    int differing_rows = 0;
    for (int y = 0; y < kHeight; ++y) {
      differing_rows += !std::equal(expected.pixel(0, y), expected.pixel(0, y) + view.width * 4,
                                    at(pixels, 0, y));
    }
    return differing_rows;
  };

  // With its own clear: the view as the image, the columns right of it
  // untouched; the caller's scissor state and viewport come back.
  clear_to(0.0f, 1.0f, 0.0f);
  glEnable(GL_SCISSOR_TEST);
  glScissor(1, 2, 3, 4);
  glViewport(0, 0, 7, 5);
  renderer.render(list, camera(), view);
  EXPECT_TRUE(glIsEnabled(GL_SCISSOR_TEST));
  GLint box[4] = {};
  glGetIntegerv(GL_SCISSOR_BOX, box);
  EXPECT_EQ(box[0], 1);
  EXPECT_EQ(box[3], 4);
  GLint viewport[4] = {};
  glGetIntegerv(GL_VIEWPORT, viewport);
  EXPECT_EQ(viewport[2], 7);
  std::vector<std::uint8_t> pixels = target.read();
  EXPECT_EQ(view_matches(pixels), 0);
  for (const int x : {view.width, kWidth - 1}) {
    for (const int y : {0, kHeight / 2, kHeight - 1}) {
      const std::uint8_t* p = at(pixels, x, y);
      EXPECT_EQ(p[0], 0) << x << ", " << y;
      EXPECT_EQ(p[1], 255) << x << ", " << y;
    }
  }

  // Without: the caller cleared to the background, and the result is the same.
  const Rgba& background = renderer.options().background;
  clear_to(background.r, background.g, background.b);
  renderer.render(list, camera(), view, /*clear=*/false);
  EXPECT_FALSE(glIsEnabled(GL_SCISSOR_TEST));
  pixels = target.read();
  EXPECT_EQ(view_matches(pixels), 0);
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));

  EXPECT_THROW(renderer.render(list, camera(), Viewport{-1, 0, 10, 10}), std::invalid_argument);
  EXPECT_THROW(renderer.render(list, camera(), Viewport{0, 0, 0, 10}), std::invalid_argument);
}

// A closed 0.2 m cube as a mesh in its own frame G (its centre), 12
// triangles counter-clockwise seen from outside.
struct CubeMesh {
  std::vector<Eigen::Vector3d> vertices_G;
  std::vector<Eigen::Vector3i> triangles;
};
std::shared_ptr<const CubeMesh> cube_mesh() {
  auto m = std::make_shared<CubeMesh>();
  for (int i = 0; i < 8; ++i)
    m->vertices_G.emplace_back((i & 1) ? 0.1 : -0.1, (i & 2) ? 0.1 : -0.1, (i & 4) ? 0.1 : -0.1);
  // Each face's corners counter-clockwise seen from outside.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m->triangles.emplace_back(f[0], f[1], f[2]);
    m->triangles.emplace_back(f[0], f[2], f[3]);
  }
  return m;
}

// The list with `mesh` at X_WG, as a mesh or as its triangles posed in W.
DrawList mesh_on_table(const std::shared_ptr<const CubeMesh>& mesh, const Eigen::Isometry3d& X_WG,
                       bool as_triangles) {
  DrawList list;
  list.table = TablePlane{};
  if (!as_triangles) {
    list.add_mesh(mesh, mesh->vertices_G, mesh->triangles, X_WG, kRed);
    return list;
  }
  for (const Eigen::Vector3i& t : mesh->triangles)
    list.add_triangle(X_WG * mesh->vertices_G[t[0]], X_WG * mesh->vertices_G[t[1]],
                      X_WG * mesh->vertices_G[t[2]], kRed);
  return list;
}

// A mesh drawn at its pose (uploaded once, moved by its model matrix) looks
// as its triangles posed in W do, wherever it moves; and its vertices go to
// the GPU once while frames show it, again only after a frame without it.
TEST_F(RendererTest, AMeshIsUploadedOnceAndDrawnAtItsPose) {
  const auto mesh = cube_mesh();
  const long uploaded = renderer_->meshes_uploaded();
  for (int step = 0; step < 4; ++step) {
    const Eigen::Isometry3d X_WG =
        make_pose(Eigen::Vector3d(0.05 * step, 0.0, 0.1 + 0.02 * step),
                  Eigen::AngleAxisd(0.3 * step, Eigen::Vector3d::UnitZ()).toRotationMatrix());
    const Image as_mesh = renderer_->render_to_image(mesh_on_table(mesh, X_WG, false), camera(),
                                                     kWidth, kHeight);
    EXPECT_EQ(renderer_->meshes_uploaded(), uploaded + 1) << "step " << step;
    const Image as_triangles =
        renderer_->render_to_image(mesh_on_table(mesh, X_WG, true), camera(), kWidth, kHeight);
    // The same picture, but for rounding at the triangles' edges.
    int differing = 0;
    for (size_t i = 0; i < as_mesh.rgba.size(); ++i)
      differing += std::abs(int(as_mesh.rgba[i]) - int(as_triangles.rgba[i])) > 8 ? 1 : 0;
    EXPECT_LT(differing, 200) << "step " << step;
    const std::uint8_t* p = pixel_at(as_mesh, X_WG.translation() + Eigen::Vector3d(0, 0, 0.1));
    EXPECT_GT(p[0], 2 * p[2]) << "step " << step << ": the cube's top is not red";
  }
}

TEST_F(RendererTest, RefusesBadSizesAndCameras) {
  const DrawList list = box_on_table();
  EXPECT_THROW(renderer_->render_to_image(list, camera(), 0, 10), std::invalid_argument);
  EXPECT_THROW(renderer_->render_to_image(list, camera(), 10, -1), std::invalid_argument);
  Camera bad = camera();
  bad.target = bad.eye;
  EXPECT_THROW(renderer_->render_to_image(list, bad, 10, 10), std::invalid_argument);
  // Still usable afterwards.
  EXPECT_EQ(renderer_->render_to_image(list, camera(), 16, 16).rgba.size(), 16u * 16u * 4u);
}

TEST_F(RendererTest, PngRoundTripKeepsThePixels) {
  // A richer scene, also left in the working directory for a look by eye.
  DrawList list = box_on_table();
  list.add_cylinder(make_pose(Eigen::Vector3d(0.3, 0.15, 0.15)), 0.06, 0.3, kBlue);
  list.add_sphere(Eigen::Vector3d(-0.3, 0.2, 0.1), 0.1, Rgba{0.2f, 0.75f, 0.25f, 1.0f});
  list.add_box(make_pose(Eigen::Vector3d(0.0, 0.35, 0.1)), Eigen::Vector3d(0.3, 0.2, 0.2),
               Rgba{1.0f, 0.9f, 0.1f, 0.3f});
  list.add_line(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.3, 0.0, 0.0), 3.0f, Rgba{1, 0, 0, 1});
  list.add_line(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, 0.3, 0.0), 3.0f, Rgba{0, 1, 0, 1});
  list.add_line(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, 0.0, 0.3), 3.0f, Rgba{0, 0, 1, 1});
  list.solids[1].highlight = true;
  Camera view = camera_preset(CameraView::kIso, list.bounds(), 640.0 / 480.0);
  const Image image = renderer_->render_to_image(list, view, 640, 480);
  const std::string path = "render_sample.png";
  write_png(path, image);

  int width = 0;
  int height = 0;
  int channels = 0;
  std::unique_ptr<stbi_uc, void (*)(void*)> loaded(
      stbi_load(path.c_str(), &width, &height, &channels, 4), stbi_image_free);
  ASSERT_NE(loaded, nullptr) << stbi_failure_reason();
  EXPECT_EQ(width, image.width);
  EXPECT_EQ(height, image.height);
  EXPECT_TRUE(std::equal(image.rgba.begin(), image.rgba.end(), loaded.get()));
}

TEST_F(RendererTest, WritePngNamesThePathOnFailure) {
  const Image image = renderer_->render_to_image(box_on_table(), camera(), 8, 8);
  const std::string path = "/nonexistent-dir-for-vdt/picture.png";
  try {
    write_png(path, image);
    FAIL() << "no exception";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(path), std::string::npos) << error.what();
  }
  EXPECT_THROW(write_png("empty.png", Image{}), std::runtime_error);
}

TEST(HeadlessContext, RendererNeedsACurrentContextAndALight) {
  EXPECT_THROW(Renderer{}, std::runtime_error);
  HeadlessContext context;
  RenderOptions options;
  options.light_direction_W.setZero();
  EXPECT_THROW(Renderer{options}, std::invalid_argument);
}

TEST(HeadlessContext, TwoContextsCoexist) {
  HeadlessContext first;
  {
    HeadlessContext second;
    Renderer renderer;
    EXPECT_EQ(renderer.render_to_image(DrawList{}, Camera{}, 4, 4).rgba.size(), 64u);
  }
  // Destroying the second must leave the first (and the shared display) usable.
  first.make_current();
  Renderer renderer;
  const Image image = renderer.render_to_image(DrawList{}, Camera{}, 4, 4);
  EXPECT_EQ(image.pixel(0, 0)[0],
            static_cast<std::uint8_t>(renderer.options().background.r * 255.0f + 0.5f));
}

}  // namespace
}  // namespace vdt::render
