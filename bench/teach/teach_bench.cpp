// BM_TeachStep: one hand-sensor sample through the whole teaching loop (One
// Euro filter, gesture, binding, 5-DOF projection, IK, ranges, contact
// queries against a scene of 20 objects, recording). Goal (issue 3): under
// 20 us, at least 200 times inside the 4.17 ms period of a 240 Hz tracker.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>

#include "vdt/core/units.hpp"
#include "vdt/teach/session.hpp"

namespace {

using namespace vdt;

constexpr double kTrackerPeriod = 1.0 / 240.0;

// 20 cubes on a grid in front of the robot, clear of each other.
Json twenty_objects_scene(const Joints& q0) {
  Json objects = Json::array();
  for (int i = 0; i < 20; ++i) {
    const double x = -200 + 100 * (i % 5), y = 200 + 60 * (i / 5);
    objects.push_back({{"name", "box" + std::to_string(i)},
                       {"shape", "box"},
                       {"size", {25, 25, 25}},
                       {"position", {x, y, 0}}});
  }
  Json joints = Json::array();
  for (double q : q0)
    joints.push_back(rad_to_deg(q));
  return {{"format", "vdt-scene"},
          {"version", 2},
          {"units", {{"length", "mm"}, {"angle", "deg"}}},
          {"robot", {{"model", "rv-m1"}, {"joints", joints}}},
          {"objects", objects}};
}

void BM_TeachStep(benchmark::State& state) {
  const RobotModel robot = load_robot_model("rv-m1");
  // Start with the hand pointing down 60 mm above the cubes.
  const IkResult ik = solve_ik(robot, Pose5{Vector3d(0.0, 0.32, 0.085), -kPi / 2, 0}, Joints{});
  Scene scene = parse_scene(twenty_objects_scene(ik.q), "bench-scene");
  TeachOptions options;
  options.filter = true;
  TeachSession session(robot, std::move(scene), options);
  // The palm wraps the hand; a grasp gesture binds it on the first sample.
  const Isometry3d X_WT0 = session.frames().X_WT;
  const Isometry3d X_WP0 = X_WT0 * robot.X_FT().inverse() * make_pose(Vector3d(0.03, 0, 0));
  hand::HandSample s;
  s.flex_count = 5;
  s.flex.fill(0.9);
  double t = 0;
  long i = 0;
  for (auto _ : state) {
    // A slow circle over the cubes, 240 Hz samples.
    t += kTrackerPeriod;
    s.t = t;
    const double a = 0.5 * t;
    s.X_WP =
        make_pose(Vector3d(0.08 * std::sin(a), 0.04 * (1 - std::cos(a)), 0), Matrix3d::Identity()) *
        X_WP0;
    session.step(s);
    ++i;
  }
  state.counters["waypoints"] = session.counters().waypoints;
  state.counters["contacts"] = session.counters().contact;
  state.counters["bound"] = session.state().bound ? 1 : 0;
}
BENCHMARK(BM_TeachStep)->Repetitions(5)->ReportAggregatesOnly(true)->Unit(benchmark::kMicrosecond);

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs)
      if (r.aggregate_name == "median")
        median_us = r.GetAdjustedRealTime();
    ConsoleReporter::ReportRuns(runs);
  }
  double median_us = 0;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  if (reporter.median_us > 0)
    std::printf(
        "\nteach step median %.2f us (goal < 20 us); %.0f steps fit in the 4.17 ms period "
        "of a 240 Hz tracker (goal >= 200)\n",
        reporter.median_us, kTrackerPeriod * 1e6 / reporter.median_us);
  benchmark::Shutdown();
  return 0;
}
