// BM_Refine: refinement of a long noisy taught path against its budget of
// one second for 1 000 000 points; reports the time and the ratio to it.

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <random>

#include "vdt/program/refine.hpp"

namespace vdt {
namespace {

constexpr int kPoints = 1'000'000;
constexpr double kBudgetSeconds = 1.0;

// A smooth joint path sampled at 100 Hz with sensor-like noise, seeded.
Program make_noisy_path(const RobotModel& model) {
  Program p;
  p.robot_name = model.name;
  p.tool_length = model.dims.tool_length;
  std::mt19937_64 rng(42);
  std::normal_distribution<double> noise(0.0, deg_to_rad(0.005));
  p.waypoints.resize(kPoints);
  for (int i = 0; i < kPoints; ++i) {
    const double t = 0.01 * i;
    Waypoint& w = p.waypoints[i];
    w.t = t;
    w.q = {0.8 * std::sin(0.05 * t), 0.6 + 0.3 * std::sin(0.031 * t + 1),
           -1.0 + 0.4 * std::sin(0.023 * t), -0.5 + 0.5 * std::sin(0.041 * t + 2),
           1.5 * std::sin(0.017 * t)};
    for (double& q : w.q)
      q += noise(rng);
    w.pose = tool_pose5(model, w.q);
    w.opening = 0.03;
  }
  return p;
}

void BM_Refine(benchmark::State& state) {
  const RobotModel model = load_robot_model("rv-m1");
  const Program program = make_noisy_path(model);
  double seconds = 0;
  int after = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    RefineResult r = refine_program(program);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    after = r.points_after;
    benchmark::DoNotOptimize(r);
  }
  state.counters["seconds"] = seconds;
  state.counters["ratio_to_1s_budget"] = seconds / kBudgetSeconds;
  state.counters["points_after"] = after;
}
BENCHMARK(BM_Refine)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace vdt

BENCHMARK_MAIN();
