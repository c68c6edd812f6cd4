// BM_PhysicsVerify: the physical run (vdt verify --physics) of the paper's
// three experiments' programs (tests/data/physics/experimentN.program.json,
// refined programs of `vdt experiment N --trials 1`). Reports simulated
// seconds per wall second and its ratio to the goal of issue 15 (at least 20),
// and simulated seconds per CPU second of the process.

#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <string>

#include "vdt/physics/physics.hpp"

namespace {

// Simulated seconds per wall second that issue 15 asks for.
constexpr double kGoalSpeedup = 20.0;

void BM_PhysicsVerify(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const vdt::Task task = vdt::load_task(std::string(VDT_PHYSICS_PROGRAMS_DIR) + "/experiment" +
                                        std::to_string(n) + ".program.json");
  double simulated = 0, wall = 0, cpu = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    const vdt::physics::PhysicsResult r = vdt::physics::simulate(task);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    simulated += r.simulated;
    benchmark::DoNotOptimize(r.steps);
  }
  const double speedup = wall > 0 ? simulated / wall : 0;
  state.counters["simulated_s_per_wall_s"] = speedup;
  state.counters["ratio_to_goal"] = speedup / kGoalSpeedup;
  // The same per CPU second: on a shared machine the wall clock counts the others' work.
  state.counters["simulated_s_per_cpu_s"] = cpu > 0 ? simulated / cpu : 0;
  state.SetLabel("experiment " + std::to_string(n));
}
BENCHMARK(BM_PhysicsVerify)->DenseRange(1, 3)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
