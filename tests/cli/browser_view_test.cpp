// The cell drawn in the browser page (web/cell.js, three.js) from vdt's
// scene and state messages, seen in screenshots of plain headless Chromium:
// `chromium --headless --screenshot --virtual-time-budget=12000
// --enable-unsafe-swiftshader --use-gl=angle --use-angle=swiftshader URL`,
// where animation frames run only at the capture. The robot is where vdt's
// camera projects it (its orange arm links are orange there), its picture
// moves after a replayed hand grasped and moved it, and the same holds over
// https (--tls). Skipped (with the reason) only when chromium or the npm
// files are absent. About 40 s.

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>

#include "support/browser_page.hpp"
#include "support/bundled_files.hpp"
#include "support/json_vectors.hpp"
#include "support/pixel_colour.hpp"
#include "support/stb_png_reader.hpp"
#include "support/temp_dir.hpp"
#include "support/vdt_process.hpp"
#include "support/web_client.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/core/units.hpp"
#include "vdt/render/camera.hpp"

namespace vdt {
namespace {

namespace fs = std::filesystem;

// The page's 3-D view [px] (web/index.html) and its background, vdt
// render's clear colour (0.80, 0.84, 0.88) in 8 bits.
constexpr int kViewWidth = 800, kViewHeight = 600;
constexpr int kBackground[3] = {204, 214, 224};
// The arm's orange links (data/robots/rv-m1.json: 0.93, 0.55, 0.18, hue
// 28 deg) lit by the page's lights: hue and saturation bounds.
// (The skin's 0.93, 0.73, 0.60 has saturation 0.35, the red cube's hue is 9 deg.)
constexpr double kOrangeHueMin = 12, kOrangeHueMax = 45, kOrangeSaturationMin = 0.55;
// The plain screenshot's budget of virtual time [ms], as the issue gives it.
constexpr const char* kVirtualTimeBudget = "--virtual-time-budget=12000";

struct Screenshot {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
  const unsigned char* at(int x, int y) const { return &rgb[3 * (size_t(y) * width + x)]; }
};

Screenshot read_png(const fs::path& file) {
  Screenshot s;
  int channels = 0;
  unsigned char* data = stbi_load(file.c_str(), &s.width, &s.height, &channels, 3);
  if (data == nullptr)
    return s;
  s.rgb.assign(data, data + 3 * size_t(s.width) * s.height);
  stbi_image_free(data);
  return s;
}

bool orange(const unsigned char* p) {
  double h = 0, sat = 0, v = 0;
  test::pixel_hsv(p, h, sat, v);
  return h >= kOrangeHueMin && h <= kOrangeHueMax && sat >= kOrangeSaturationMin;
}

// The 3-D view's top-left corner in the screenshot: the first row and column
// of its background colour (the page around it is dark).
std::pair<int, int> view_corner(const Screenshot& s) {
  int x0 = s.width, y0 = s.height;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const unsigned char* p = s.at(x, y);
      if (p[0] == kBackground[0] && p[1] == kBackground[1] && p[2] == kBackground[2]) {
        x0 = std::min(x0, x);
        y0 = std::min(y0, y);
      }
    }
  return {x0, y0};
}

// Orange pixels within `radius` of (x, y) in the screenshot.
int orange_near(const Screenshot& s, int x, int y, int radius) {
  int n = 0;
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const int px = x + dx, py = y + dy;
      if (px >= 0 && py >= 0 && px < s.width && py < s.height && orange(s.at(px, py)))
        ++n;
    }
  return n;
}

int orange_pixels(const Screenshot& s) {
  int n = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x)
      n += orange(s.at(x, y)) ? 1 : 0;
  return n;
}

// The scene and the latest state a page gets when it connects.
struct Cell {
  Json scene, state;
};
Cell cell_of(int port, const std::string& token, bool tls) {
  test::WebSocketClient ws(port, "/ws?token=" + token, tls);
  EXPECT_TRUE(ws.ok()) << ws.status_line();
  Cell c;
  for (int i = 0; i < 3 && ws.ok(); ++i) {
    const Json j = Json::parse(ws.receive_text());
    if (j["type"] == "scene")
      c.scene = j;
    if (j["type"] == "state")
      c.state = j;
  }
  return c;
}

// The scene message's camera (vdt's).
render::Camera camera_of(const Cell& c) {
  render::Camera camera;
  const Json& j = c.scene["camera"];
  camera.eye = test::vector3_of(j["eye"]);
  camera.target = test::vector3_of(j["target"]);
  camera.up = test::vector3_of(j["up"]);
  camera.fov_y = deg_to_rad(j["fov_y_deg"].get<double>());
  return camera;
}

// Where solid `i`'s centre lands in the 3-D view [px], by vdt's camera.
Eigen::Vector2d projected(const Cell& c, int i) {
  const render::Camera camera = camera_of(c);
  const Json& p = c.state["poses"];
  const Vector3d p_W(p[7 * i].get<double>(), p[7 * i + 1].get<double>(),
                     p[7 * i + 2].get<double>());
  return camera.project_to_pixel(p_W, kViewWidth, kViewHeight).value_or(Eigen::Vector2d(-1, -1));
}

// The robot's largest orange solid (an arm link), by the scene's colours.
int orange_link(const Cell& c) {
  const Json& robot = c.scene["groups"]["robot"];
  int best = -1;
  double best_size = 0;
  for (int i = robot[0].get<int>(); i < robot[1].get<int>(); ++i) {
    const Json& s = c.scene["solids"][i];
    const unsigned char rgb[3] = {static_cast<unsigned char>(255 * s["color"][0].get<double>()),
                                  static_cast<unsigned char>(255 * s["color"][1].get<double>()),
                                  static_cast<unsigned char>(255 * s["color"][2].get<double>())};
    const double size =
        s["size"][0].get<double>() * s["size"][1].get<double>() * s["size"][2].get<double>();
    if (orange(rgb) && size > best_size) {
      best = i;
      best_size = size;
    }
  }
  return best;
}

class BrowserView : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const std::string why = test::browser_test_unavailable(); !why.empty())
      GTEST_SKIP() << why;
    fs::create_directories(dir() / "replay");
  }
  const fs::path& dir() const { return tmp_.path(); }

  // A plain headless screenshot of the page, as the issue gives the command
  // (and a profile of its own, no sandbox: the tests run as root in CI).
  Screenshot screenshot(const std::string& url, const std::string& name, bool tls = false) {
    std::vector<std::string> args{"--headless",
                                  "--screenshot=" + (dir() / (name + ".png")).string(),
                                  "--window-size=1280,900",
                                  kVirtualTimeBudget,
                                  "--enable-unsafe-swiftshader",
                                  "--use-gl=angle",
                                  "--use-angle=swiftshader",
                                  "--no-sandbox",
                                  "--no-first-run",
                                  "--user-data-dir=" + (dir() / (name + "_profile")).string()};
    if (tls)
      args.push_back("--ignore-certificate-errors");
    args.push_back(url + "&mode=none");
    test::ChildProcess chromium(test::kChromium, args, dir(), name, /*own_group=*/true);
    chromium.wait();
    return read_png(dir() / (name + ".png"));
  }

  // Checks that the robot's orange link is drawn where vdt's camera puts it;
  // returns that place in the screenshot.
  Eigen::Vector2d expect_robot_at(const Screenshot& s, const Cell& c, const std::string& what) {
    EXPECT_GT(s.width, 0) << what << ": no screenshot";
    if (s.width == 0)
      return {};
    const auto [x0, y0] = view_corner(s);
    EXPECT_LT(x0, s.width / 2) << what << ": no 3-D view in the screenshot";
    const int link = orange_link(c);
    EXPECT_GE(link, 0) << what;
    const Eigen::Vector2d p = Eigen::Vector2d(x0, y0) + projected(c, link);
    constexpr int kRadius = 2;  // 5 x 5 pixels around the projected centre
    EXPECT_GE(orange_near(s, int(p.x()), int(p.y()), kRadius), 20)
        << what << ": the arm link is not drawn at (" << p.transpose() << ")";
    return p;
  }

  test::TempDir tmp_;
};

int port_of(const std::string& url) {
  return std::stoi(url.substr(url.rfind(':') + 1));
}
std::string token_of(const std::string& url) {
  return url.substr(url.find("token=") + 6);
}

TEST_F(BrowserView, TheRobotIsDrawnWhereVdtsCameraPutsItAndMovesWithAReplayedHand) {
  test::write_grasp_replay(dir() / "replay" / "grasp.jsonl");
  test::VdtProcess vdt(
      {"teach", "--scene", test::default_scene_path(), "--live", "browser:0", "--replay-dir",
       (dir() / "replay").string(), "--duration", "300", "--out", (dir() / "live.json").string()},
      dir(), "vdt");
  const std::string url =
      vdt.wait_for_stderr(R"re(\{"url": "(http://127\.0\.0\.1:\d+/\?token=[0-9a-f]{32})"\})re");
  ASSERT_FALSE(url.empty());
  const Cell before = cell_of(port_of(url), token_of(url), false);
  ASSERT_TRUE(before.scene.is_object() && before.state.is_object());
  const Screenshot first = screenshot(url, "before");
  const Eigen::Vector2d at_first = expect_robot_at(first, before, "before");

  // A replayed hand grasps the robot's hand and lifts it 3 cm.
  {
    auto page = test::headless_chromium(url + "&replay=grasp.jsonl&view=320x240", dir(), "replay");
    test::finish_replay(*page, test::kGraspReplayFrames, test::kGraspReplayFrames);
  }
  const Cell after = cell_of(port_of(url), token_of(url), false);
  EXPECT_TRUE(after.state["status"]["bound"].get<bool>()) << after.state["status"].dump();
  const Screenshot second = screenshot(url, "after");
  const Eigen::Vector2d at_second = expect_robot_at(second, after, "after");
  // The arm moved in vdt's states (its most moved solid, on the screen), and
  // its picture moved: the orange pixels changed.
  double moved_px = 0;
  const Json& robot = before.scene["groups"]["robot"];
  for (int i = robot[0].get<int>(); i < robot[1].get<int>(); ++i)
    moved_px = std::max(moved_px, (projected(after, i) - projected(before, i)).norm());
  EXPECT_GT(moved_px, 5.0) << "the arm link at " << at_first.transpose() << " -> "
                           << at_second.transpose();
  int changed = 0;
  for (int y = 0; y < std::min(first.height, second.height); ++y)
    for (int x = 0; x < std::min(first.width, second.width); ++x)
      changed += orange(first.at(x, y)) != orange(second.at(x, y)) ? 1 : 0;
  EXPECT_GT(changed, 100) << "orange pixels: " << orange_pixels(first) << " -> "
                          << orange_pixels(second);
  vdt.signal(SIGTERM);
  vdt.wait();
}

TEST_F(BrowserView, OverHttpsToo) {
  const test::TlsFiles tls = test::make_self_signed_certificate(dir());
  test::VdtProcess vdt(
      {"teach", "--scene", test::default_scene_path(), "--live", "browser:0", "--tls", tls.cert,
       tls.key, "--duration", "120", "--out", (dir() / "tls.json").string()},
      dir(), "vdt_tls");
  const std::string url =
      vdt.wait_for_stderr(R"re(\{"url": "(https://127\.0\.0\.1:\d+/\?token=[0-9a-f]{32})"\})re");
  ASSERT_FALSE(url.empty());
  const Cell cell = cell_of(port_of(url), token_of(url), true);
  ASSERT_TRUE(cell.scene.is_object() && cell.state.is_object());
  expect_robot_at(screenshot(url, "tls", true), cell, "https");
  vdt.signal(SIGTERM);
  vdt.wait();
}

// Pixels of the row through (x, y), within `reach` of x, whose colour is
// within `tolerance` of `rgb` (8 bits) in every channel.
int pixels_of_colour_across(const Screenshot& s, int x, int y, const int rgb[3], int reach,
                            int tolerance) {
  int n = 0;
  for (int px = std::max(0, x - reach); px <= std::min(s.width - 1, x + reach); ++px) {
    const unsigned char* p = s.at(px, y);
    bool near = true;
    for (int k = 0; k < 3; ++k)
      near = near && std::abs(int(p[k]) - rgb[k]) <= tolerance;
    n += near ? 1 : 0;
  }
  return n;
}

// An auxiliary line is drawn wider than WebGL's 1-pixel lines: experiment
// 3's hole axis (3 px wide, cyan), across the row through a point of it
// above the block (most of the axis is inside the hole).
TEST_F(BrowserView, AuxiliaryLinesAreDrawnWiderThanOnePixel) {
  test::VdtProcess vdt(
      {"teach", "--scene", test::source_tree_path("scenes/experiment3.json"), "--live", "browser:0",
       "--duration", "300", "--out", (dir() / "live.json").string()},
      dir(), "vdt");
  const std::string url = test::wait_for_page_url(vdt);
  ASSERT_FALSE(url.empty());
  const Cell cell = cell_of(test::url_port(url), test::url_token(url), false);
  ASSERT_TRUE(cell.state.is_object());
  const Screenshot s = screenshot(url, "aux");
  ASSERT_GT(s.width, 0);
  const auto [x0, y0] = view_corner(s);
  // The hole's line: its colour and its middle, projected by vdt's camera.
  const Json* hole = nullptr;
  for (const Json& l : cell.state["lines"])
    if (l[7].get<double>() < 0.5 && l[9].get<double>() > 0.5)  // cyan, not the shaft's yellow
      hole = &l;
  ASSERT_NE(hole, nullptr) << cell.state["lines"].dump();
  const Json& l = *hole;
  const auto at = [&](int i) { return l[i].get<double>(); };
  const Vector3d a_W(at(0), at(1), at(2)), b_W(at(3), at(4), at(5));
  const Vector3d& top_W = a_W.z() > b_W.z() ? a_W : b_W;
  const Vector3d& bottom_W = a_W.z() > b_W.z() ? b_W : a_W;
  constexpr double kNearTheTop = 0.9;  // of the way from the bottom end
  const Vector3d p_W = bottom_W + kNearTheTop * (top_W - bottom_W);
  const auto p = camera_of(cell).project_to_pixel(p_W, kViewWidth, kViewHeight);
  ASSERT_TRUE(p.has_value());
  const int rgb[3] = {int(255 * at(7)), int(255 * at(8)), int(255 * at(9))};
  constexpr int kReach = 8, kTolerance = 40;  // [px], [8-bit levels]
  EXPECT_GE(pixels_of_colour_across(s, x0 + int(p->x()), y0 + int(p->y()), rgb, kReach, kTolerance),
            2)
      << "at (" << (x0 + p->x()) << ", " << (y0 + p->y()) << "), the line " << l.dump();
  vdt.signal(SIGTERM);
  vdt.wait();
}

}  // namespace
}  // namespace vdt
