// The renderer alone on the bundled scenes, drawn as the teaching window
// draws them: no multisampling, a 1024-texel shadow map of one PCF tap (the
// third arg 4 is the 4-tap soft shadows of rendered pictures), the iso view, and
// the window's view rectangle at 1280 x 720 (870 x 720, left of the 410-pixel
// sidebar). Headless, with the read-back of each frame (which the window does
// not do), so this is a lower bound of what the window's 3D view allows. The
// peer in the same run is the 60 fps budget: "budget_ratio" > 1 is within it.

#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <string>

#include "vdt/render/renderer.hpp"
#include "vdt/teach/session.hpp"
#include "vdt/viz/scene_draw.hpp"
#include "vdt/world/scene.hpp"

namespace {

constexpr int kViewWidth = 870;
constexpr int kViewHeight = 720;
constexpr double kBudgetFps = 60.0;

// CPU time of the whole process so far (all threads, llvmpipe's included) [s].
double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

const char* const kScenes[] = {"pick_and_place", "experiment1", "experiment2", "experiment3"};

// Args: scene index; shadow map side [texels] (0: none); PCF taps (1 or 4).
void BM_RenderScene(benchmark::State& state) {
  const std::string name = kScenes[state.range(0)];
  vdt::Scene scene = vdt::load_scene(std::string(VDT_SOURCE_DIR) + "/scenes/" + name + ".json");
  vdt::RobotModel robot = vdt::load_scene_robot(scene);
  const vdt::TeachSession session(std::move(robot), std::move(scene));
  vdt::render::DrawList list;
  vdt::viz::build_draw_list(session, vdt::viz::VizOptions{}, list);

  vdt::render::HeadlessContext context;
  vdt::render::RenderOptions options;
  options.msaa_samples = 1;
  options.shadow_map_size = static_cast<int>(state.range(1));
  options.soft_shadows = state.range(2) == 4;
  vdt::render::Renderer renderer(options);
  const vdt::render::Camera camera = vdt::render::camera_preset(
      vdt::render::CameraView::kIso, list.bounds(), double(kViewWidth) / kViewHeight);
  renderer.render_to_image(list, camera, kViewWidth, kViewHeight);  // first-frame set-up
  const double cpu_start = process_cpu_seconds();
  for (auto _ : state) {
    const vdt::render::Image image =
        renderer.render_to_image(list, camera, kViewWidth, kViewHeight);
    benchmark::DoNotOptimize(image.rgba.data());
  }
  // CPU a frame over all threads: steadier than wall time on a shared machine.
  state.counters["cpu_ms_per_frame"] =
      1e3 * (process_cpu_seconds() - cpu_start) / static_cast<double>(state.iterations());
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["budget_ratio"] = benchmark::Counter(
      static_cast<double>(state.iterations()) / kBudgetFps, benchmark::Counter::kIsRate);
  state.counters["solids"] = static_cast<double>(list.solids.size());
  state.SetLabel(name + " / " + context.description());
}
BENCHMARK(BM_RenderScene)
    ->ArgNames({"scene", "shadow", "taps"})
    ->ArgsProduct({{0, 1, 2, 3}, {1024}, {1}})
    ->Args({3, 1024, 4})
    ->Args({3, 0, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
