// Frame rate of the renderer on a robot-sized scene of ~60 primitives at
// 1280 x 720, headless. The peer in the same run is the 60 fps budget of the
// GUI: "budget_ratio" > 1 means faster than 60 fps.

#include <benchmark/benchmark.h>

#include <cmath>

#include "vdt/core/pose.hpp"
#include "vdt/core/units.hpp"
#include "vdt/render/renderer.hpp"

namespace {

using vdt::render::Camera;
using vdt::render::CameraView;
using vdt::render::DrawList;
using vdt::render::Rgba;

constexpr int kWidth = 1280;
constexpr int kHeight = 720;
constexpr double kBudgetFps = 60.0;

// An arm-like chain of links and joints, a rack of parts, a translucent grasp
// zone, axes and a table: 60 primitives.
DrawList make_scene() {
  DrawList list;
  list.table = vdt::render::TablePlane{};
  // Base, five links and the hand: boxes and cylinders along a bent chain.
  list.add_cylinder(vdt::make_pose({0.0, 0.0, 0.08}), 0.12, 0.16, Rgba{0.9f, 0.9f, 0.88f, 1});
  Eigen::Vector3d p(0.0, 0.0, 0.16);
  for (int i = 0; i < 6; ++i) {
    const double pitch = 0.9 - 0.35 * i;
    const Eigen::Vector3d step(0.0, 0.12 * std::cos(pitch), 0.12 * std::sin(pitch));
    list.add_box(vdt::make_pose(p + 0.5 * step, vdt::rot_x(pitch)), {0.07, 0.12, 0.06},
                 Rgba{0.92f, 0.55f, 0.12f, 1});
    list.add_cylinder(vdt::make_pose(p, vdt::rot_y(0.5 * vdt::kPi)), 0.04, 0.09,
                      Rgba{0.3f, 0.3f, 0.32f, 1});
    p += step;
  }
  // Parts on the table: a 4 x 5 grid of boxes, cylinders and spheres.
  for (int row = 0; row < 4; ++row) {
    for (int column = 0; column < 5; ++column) {
      const Eigen::Vector3d at(-0.3 + 0.15 * column, 0.3 + 0.1 * row, 0.025);
      const Rgba color{0.2f + 0.15f * column, 0.3f + 0.1f * row, 0.7f, 1};
      switch ((row + column) % 3) {
        case 0:
          list.add_box(vdt::make_pose(at, vdt::rot_z(0.2 * column)), {0.05, 0.05, 0.05}, color);
          break;
        case 1:
          list.add_cylinder(vdt::make_pose(at), 0.025, 0.05, color);
          break;
        default:
          list.add_sphere(at, 0.025, color);
          break;
      }
    }
  }
  // A peg board: 18 small cylinders.
  for (int i = 0; i < 18; ++i) {
    list.add_cylinder(vdt::make_pose({0.35 + 0.03 * (i % 3), 0.1 + 0.04 * (i / 3), 0.03}), 0.008,
                      0.06, Rgba{0.6f, 0.6f, 0.62f, 1});
  }
  // Three balls waiting on a tray.
  for (int i = 0; i < 3; ++i) {
    list.add_sphere({-0.35 + 0.06 * i, 0.15, 0.03}, 0.03, Rgba{0.85f, 0.2f, 0.2f, 1});
  }
  // A translucent grasp zone, a highlighted part, three axes and a path.
  list.add_box(vdt::make_pose({0.0, 0.45, 0.05}), {0.12, 0.12, 0.1}, Rgba{0.2f, 0.9f, 0.3f, 0.25f});
  list.solids[10].highlight = true;
  list.add_line({0, 0, 0}, {0.2, 0, 0}, 3.0f, Rgba{1, 0, 0, 1});
  list.add_line({0, 0, 0}, {0, 0.2, 0}, 3.0f, Rgba{0, 1, 0, 1});
  list.add_line({0, 0, 0}, {0, 0, 0.2}, 3.0f, Rgba{0, 0, 1, 1});
  list.add_line(p, {0.0, 0.45, 0.1}, 2.0f, Rgba{1, 1, 1, 0.8f});
  return list;
}

// Sets the frame-rate counters: fps and the ratio to the 60 fps budget.
void report(benchmark::State& state) {
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["budget_ratio"] = benchmark::Counter(
      static_cast<double>(state.iterations()) / kBudgetFps, benchmark::Counter::kIsRate);
}

// Full headless frame: shadow pass, MSAA draw, resolve and read-back into an Image.
void BM_RenderFrame(benchmark::State& state) {
  vdt::render::HeadlessContext context;
  vdt::render::RenderOptions options;
  options.msaa_samples = static_cast<int>(state.range(0));
  options.shadow_map_size = static_cast<int>(state.range(1));
  vdt::render::Renderer renderer(options);
  const DrawList list = make_scene();
  const Camera camera =
      vdt::render::camera_preset(CameraView::kIso, list.bounds(), double(kWidth) / kHeight);
  state.SetLabel(context.description());
  renderer.render_to_image(list, camera, kWidth, kHeight);  // first-frame set-up
  for (auto _ : state) {
    const vdt::render::Image image = renderer.render_to_image(list, camera, kWidth, kHeight);
    benchmark::DoNotOptimize(image.rgba.data());
  }
  state.counters["primitives"] = static_cast<double>(list.solids.size() + list.lines.size() + 1);
  report(state);
}
// Default options (4x MSAA, 2048^2 shadow map), then without MSAA, then
// without MSAA and shadows, to show what each costs.
BENCHMARK(BM_RenderFrame)
    ->ArgNames({"msaa", "shadow"})
    ->Args({4, 2048})
    ->Args({1, 2048})
    ->Args({1, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
