// A URDF arm whose links are STL meshes (the UR5 of tests/data/robots),
// taught through the browser source while headless Chromium shows the page
// (web/cell.js): each moving mesh is built once from the scene and then
// moved by its pose alone, drawn where vdt puts it, and a sample costs the
// page a state message, not the meshes' triangles again. Skipped (with the
// reason) when chromium or the npm files are absent. About 20 s.

#include <gtest/gtest.h>

#include <cstdio>
#include <regex>

#include "support/browser_page.hpp"
#include "support/devtools.hpp"
#include "support/temp_dir.hpp"
#include "viz_test_util.hpp"
#include "support/trace_builder.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/hand/sample_source.hpp"
#include "vdt/viz/page_messages.hpp"

namespace vdt::viz {
namespace {

// Counts what goes to the pages and passes it on.
class CountingLink final : public hand::PageLink {
 public:
  explicit CountingLink(hand::PageLink& link) : link_(link) {}
  void set_scene(std::string message) override {
    ++scenes;
    bytes += message.size();
    link_.set_scene(std::move(message));
  }
  void send_state(std::string message) override {
    bytes += message.size();
    last_state = message;
    link_.send_state(std::move(message));
  }
  void send(std::string message) override { link_.send(std::move(message)); }
  std::optional<hand::PageCommand> next_command() override { return link_.next_command(); }
  std::optional<std::chrono::steady_clock::time_point> last_message() const override {
    return link_.last_message();
  }
  size_t scenes = 0, bytes = 0;
  std::string last_state;

 private:
  hand::PageLink& link_;
};

// JavaScript: true when the page's mesh `i` is at p_W (within 0.1 mm).
std::string mesh_at(size_t i, const Vector3d& p_W) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "(() => { const e = window.vdtCell.meshes[%zu].matrix.elements; "
                "return Math.hypot(e[12] - %.6f, e[13] - %.6f, e[14] - %.6f) < 1e-4; })()",
                i, p_W.x(), p_W.y(), p_W.z());
  return buf;
}

// JavaScript: the pixel of the page's view under the W point p_W [CSS px
// from the view's top left, as the page's camera projects it], with mesh `i`
// shown or hidden, as "r,g,b".
std::string pixel_under(size_t i, const Vector3d& p_W, bool shown) {
  char buf[640];
  std::snprintf(buf, sizeof buf,
                "(() => { const c = window.vdtCell; c.meshes[%zu].visible = %s; c.render(); "
                "const [x, y] = c.project([%.6f, %.6f, %.6f]); const gl = c.renderer.getContext(); "
                "const r = c.renderer.getPixelRatio(), h = gl.drawingBufferHeight; "
                "const px = new Uint8Array(4); "
                "gl.readPixels(Math.floor(x * r), Math.floor(h - 1 - y * r), 1, 1, gl.RGBA, "
                "gl.UNSIGNED_BYTE, px); c.meshes[%zu].visible = true; "
                "return px[0] + ',' + px[1] + ',' + px[2]; })()",
                i, shown ? "true" : "false", p_W.x(), p_W.y(), p_W.z(), i);
  return buf;
}

TEST(PageMeshView, AMovingMeshLinkIsDrawnAtItsPoseFromAStateAlone) {
  if (const std::string why = test::browser_test_unavailable(); !why.empty())
    GTEST_SKIP() << why;
  const test::TempDir dir("page_mesh_view");
  std::string line;
  hand::SourceOptions options;
  options.announce = [&](const std::string& l) { line = l; };
  auto source = hand::open_sample_source("browser:0", options);
  std::smatch m;
  ASSERT_TRUE(std::regex_match(line, m, std::regex(R"re(^\{"url": "([^"]+)"\}$)re"))) << line;
  const std::string url = m[1].str();
  CountingLink link(*source->page());

  const Scene scene = test::ur5_mesh_scene();
  TeachSession session(load_scene_robot(scene), scene);
  PagePublisher publisher(link, session);
  publisher.publish(session);
  auto browser = test::headless_chromium_with_devtools(dir.path(), "page");
  test::DevToolsPage page(*browser);
  ASSERT_TRUE(page.ok());
  page.navigate(url + "&mode=none");
  ASSERT_TRUE(page.wait_until("window.vdtCell && window.vdtCell.states > 0 && "
                              "window.vdtCell.meshes.length > 0"));

  // Grasp the robot's hand, then lift the tool 50 mm in half a second.
  test::TraceBuilder trace(session.robot(), session.state().q);
  const Isometry3d X_WT0 = session.frames().X_WT;
  trace.hold(0.05, 1.0);
  const size_t grasped = trace.samples().size();
  trace.move_to(make_pose(X_WT0.translation() + Vector3d(0, 0, 0.05), X_WT0.linear()), 0.5, 1.0);
  render::DrawList start;
  build_draw_list(session, {}, start);
  size_t bytes_moving = 0, scenes_moving = 0, frames = 0;
  for (size_t n = 0; n < trace.samples().size(); ++n) {
    const size_t bytes = link.bytes, scenes = link.scenes;
    session.step(trace.samples()[n]);
    publisher.publish(session);
    if (n < grasped)
      continue;  // the hand appears and binds
    bytes_moving += link.bytes - bytes;
    scenes_moving += link.scenes - scenes;
    ++frames;
  }
  ASSERT_TRUE(session.state().bound);
  std::printf("page: %zu frames of a moving UR5, %zu scenes, %.0f bytes a frame\n", frames,
              scenes_moving, static_cast<double>(bytes_moving) / static_cast<double>(frames));
  EXPECT_EQ(scenes_moving, 0u);

  // The page applies each mesh's last pose; the mesh that moved most is
  // drawn under its vertices' centre (hiding it changes that pixel).
  render::DrawList end;
  build_draw_list(session, {}, end);
  ASSERT_EQ(end.meshes.size(), start.meshes.size());
  size_t moved = 0;
  double most = 0;
  for (size_t i = 0; i < end.meshes.size(); ++i) {
    const Vector3d& p_W = end.meshes[i].X_WG.translation();
    EXPECT_TRUE(page.wait_until(mesh_at(i, p_W), 20)) << "mesh " << i;
    const double d = (p_W - start.meshes[i].X_WG.translation()).norm();
    if (d > most) {
      most = d;
      moved = i;
    }
  }
  EXPECT_GT(most, 0.02);
  const render::MeshSolid& mesh = end.meshes[moved];
  Vector3d centre_G = Vector3d::Zero();
  for (const Vector3d& p_GV : mesh.vertices_G)
    centre_G += p_GV / static_cast<double>(mesh.vertices_G.size());
  const Vector3d centre_W = mesh.X_WG * centre_G;
  const Json shown = page.evaluate(pixel_under(moved, centre_W, true));
  const Json hidden = page.evaluate(pixel_under(moved, centre_W, false));
  EXPECT_NE(shown, hidden) << "mesh " << moved << " is not drawn at " << centre_W.transpose();
  test::stop_browser(*browser);
}

}  // namespace
}  // namespace vdt::viz
