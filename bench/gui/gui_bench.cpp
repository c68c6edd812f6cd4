// Frame rate of the teaching window, `vdt gui`, at 1280 x 720 on the bundled
// scenes: each iteration runs the window for a fixed number of frames (hand
// sample through the session, draw list, shadow pass and scene, ImGui panels,
// swap) and reads its --report-fps line. Idle: the operator's hand rests on
// the robot's. Moving: teach_motion.jsonl holds the grasp and moves the bound
// robot through a loop, so every frame draws a new arm, hand and shadow (the
// run fails if the session refused any of its goals). The peer in the same
// run is the 60 fps budget: "budget_ratio" = fps / 60, > 1 is within it.
// Without a DISPLAY the window runs under xvfb-run -a (Mesa llvmpipe on a
// machine without GPU).

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace {

constexpr double kBudgetFps = 60.0;
constexpr int kFrames = 300;  // the length of teach_motion.jsonl

const char* const kScenes[] = {"pick_and_place", "experiment1", "experiment2", "experiment3"};

// Runs vdt gui and returns its JSON report.
nlohmann::json run_gui(const std::string& args) {
  const std::string prefix =
      std::getenv("DISPLAY") ? "" : "xvfb-run -a -s '-screen 0 1600x1000x24' ";
  const std::string cmd = prefix + VDT_CLI_PATH + " gui " + args + " 2>/dev/null";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe)
    throw std::runtime_error("cannot run " + cmd);
  std::string out;
  char buf[4096];
  while (const size_t n = std::fread(buf, 1, sizeof buf, pipe))
    out.append(buf, n);
  const int status = ::pclose(pipe);
  if (status != 0)
    throw std::runtime_error(cmd + " failed (status " + std::to_string(status) + ")");
  return nlohmann::json::parse(out);
}

// Runs the window once per iteration with `args` and reports its frame rate;
// `refused(report)` names why a run does not count (an error), or is null.
template <typename Refused>
void measure_frames(benchmark::State& state, const std::string& args, Refused&& refused,
                    const std::string& label) {
  double fps_sum = 0;
  int runs = 0;
  std::string gl_renderer;
  for (auto _ : state) {
    const nlohmann::json report = run_gui(args);
    if (const char* why = refused(report)) {
      state.SkipWithError(why);
      return;
    }
    fps_sum += report.at("mean_fps").get<double>();
    gl_renderer = report.at("gl_renderer").get<std::string>();
    ++runs;
  }
  const double fps = runs ? fps_sum / runs : 0;
  state.counters["fps"] = fps;
  state.counters["budget_ratio"] = fps / kBudgetFps;
  state.SetLabel(label + " / " + gl_renderer);
}

// Args: scene index, shadow map side [texels] (0: no shadows), panels (1) or
// the bare view (0), moving (1) or idle (0).
void BM_GuiFrames(benchmark::State& state) {
  const std::string scene =
      std::string(VDT_SOURCE_DIR) + "/scenes/" + kScenes[state.range(0)] + ".json";
  const bool moving = state.range(3) != 0;
  const std::string args =
      "--scene " + scene + " --size 1280x720 --frames " + std::to_string(kFrames) +
      " --report-fps --shadow-map " + std::to_string(state.range(1)) +
      (state.range(2) ? "" : " --hide-panels") +
      (moving ? " --script " + std::string(VDT_SOURCE_DIR) + "/bench/gui/teach_motion.jsonl" : "");
  const auto refused = [&](const nlohmann::json& report) -> const char* {
    if (moving && report.at("rejected_goals").get<int>() != 0)
      return "the session refused goals of teach_motion.jsonl: the arm did not move";
    return nullptr;
  };
  measure_frames(state, args, refused,
                 std::string(kScenes[state.range(0)]) +
                     (state.range(1) ? " shadows " : " no shadows ") +
                     (state.range(2) ? "panels " : "bare ") + (moving ? "moving" : "idle"));
}

BENCHMARK(BM_GuiFrames)
    ->ArgNames({"scene", "shadow", "panels", "moving"})
    ->ArgsProduct({{0, 1, 2, 3}, {1024}, {1}, {0, 1}})
    ->Args({0, 0, 1, 1})
    ->Args({0, 1024, 0, 1})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

// The window with the Program tab's timeline and plots open while the
// program plays (timeline_motion.jsonl). Args: scene index.
void BM_GuiFramesTimeline(benchmark::State& state) {
  const std::string scene =
      std::string(VDT_SOURCE_DIR) + "/scenes/" + kScenes[state.range(0)] + ".json";
  const std::string args = "--scene " + scene + " --size 1280x720 --frames " +
                           std::to_string(kFrames) + " --report-fps --shadow-map 1024 --script " +
                           std::string(VDT_SOURCE_DIR) + "/bench/gui/timeline_motion.jsonl";
  const auto refused = [](const nlohmann::json& report) -> const char* {
    if (report.at("waypoints").get<int>() < 2)
      return "timeline_motion.jsonl taught no program: nothing on the timeline";
    return nullptr;
  };
  measure_frames(state, args, refused,
                 std::string(kScenes[state.range(0)]) + " timeline and plots playing");
}

BENCHMARK(BM_GuiFramesTimeline)
    ->ArgNames({"scene"})
    ->Arg(0)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
