// BM_VerifyProgram: replay of a 10 000-waypoint program in a scene the size of
// the paper's first experiment (three cubes). Reports configurations checked
// per second; goal (issue 4): at least 200 000 a second, with a broad phase.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>

#include "vdt/core/units.hpp"
#include "vdt/verify/verify.hpp"

namespace {

using namespace vdt;

Json experiment1_scene() {
  return {{"format", "vdt-scene"},
          {"version", 1},
          {"units", {{"length", "mm"}, {"angle", "deg"}}},
          {"objects",
           {{{"name", "object1"},
             {"shape", "box"},
             {"size", {30, 30, 30}},
             {"position", {300, 200, 0}}},
            {{"name", "object2"},
             {"shape", "box"},
             {"size", {20, 20, 20}},
             {"position", {300, 300, 0}}},
            {{"name", "object3"},
             {"shape", "box"},
             {"size", {15, 15, 15}},
             {"position", {250, 250, 0}}}}}};
}

// A taught-looking path: the tool wanders over the cubes, 40-80 mm above
// them, about 1 mm between waypoints.
Program wandering_program(const RobotModel& robot, const Json& scene, int n) {
  Program p;
  p.robot_name = robot.name;
  p.tool_length = robot.dims.tool_length;
  p.scene = scene;
  Joints q{};
  for (int i = 0; i < n; ++i) {
    const double s = i * 0.004;
    const Vector3d x(0.27 + 0.05 * std::sin(s), 0.25 + 0.06 * std::sin(0.7 * s),
                     0.09 + 0.02 * std::sin(1.3 * s));
    const IkResult ik = solve_ik(robot, Pose5{x, -kPi / 2, 0}, q);
    q = ik.q;
    Waypoint w;
    w.t = i / 120.0;
    w.q = q;
    w.pose = tool_pose5(robot, q);
    w.opening = robot.max_opening;
    p.waypoints.push_back(w);
  }
  return p;
}

void BM_VerifyProgram(benchmark::State& state) {
  const RobotModel robot = load_robot_model("rv-m1");
  const Json scene_json = experiment1_scene();
  const Scene scene = parse_scene(scene_json, "experiment1-like");
  const Program program = wandering_program(robot, scene_json, 10000);
  long configurations = 0;
  bool ok = true;
  for (auto _ : state) {
    const VerifyReport r = verify_program(program, scene, robot);
    configurations += r.configurations_checked;
    ok = ok && r.problems.empty();
  }
  state.counters["configs_per_s"] =
      benchmark::Counter(static_cast<double>(configurations), benchmark::Counter::kIsRate);
  state.counters["ratio_to_200k"] = benchmark::Counter(
      static_cast<double>(configurations) / 200000.0, benchmark::Counter::kIsRate);
  state.counters["clean"] = ok ? 1 : 0;
}
BENCHMARK(BM_VerifyProgram)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
