// The cost of self-collision (world/self_collision.hpp) in teaching's query,
// RobotCollisionRules::first_collision, on an empty table: the UR5 with its
// self pairs, against two peers measured in the same run, the same UR5
// without them (its model's description dropped, so no self pairs) and the
// RV-M1 (none by design). The configurations are random within the joint
// limits and free of the table and of the arm itself, so every query visits
// every pair (the worst case: no early return).

#include <benchmark/benchmark.h>

#include <ctime>
#include <random>

#include "vdt/robot/arm_model.hpp"
#include "vdt/robot/kinematics.hpp"
#include "vdt/world/collision.hpp"

namespace {

using namespace vdt;

/// Free configurations posed per arm.
constexpr int kConfigurations = 256;
/// Queries of each peer timed before the benchmark's own loop.
constexpr int kPeerRounds = 20;

// CPU time of this process [s].
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// An arm's worlds at free random configurations, with its rules.
struct Posed {
  RobotModel robot;
  std::vector<CollisionWorld> worlds;
  std::unique_ptr<RobotCollisionRules> rules;
  int self_pairs = 0;

  explicit Posed(RobotModel model) : robot(std::move(model)) {
    const CollisionWorld empty(robot, {});
    rules = std::make_unique<RobotCollisionRules>(robot, empty);
    self_pairs = static_cast<int>(self_collision_pairs(robot, empty).size());
    std::mt19937 rng(26);
    RobotFrames frames;
    frames.resize(robot);
    while (static_cast<int>(worlds.size()) < kConfigurations) {
      Joints q = robot.zero_joints();
      for (int j = 0; j < robot.dof(); ++j)
        q[j] = std::uniform_real_distribution<double>(robot.lower[j], robot.upper[j])(rng);
      CollisionWorld w = empty;
      forward_kinematics(robot, q, robot.max_opening, frames);
      w.set_robot(frames);
      if (!rules->first_collision(w, -1))
        worlds.push_back(std::move(w));
    }
  }
  // One query per world; returns how many collided (none).
  int sweep(const RobotCollisionRules& with) const {
    int hits = 0;
    for (const CollisionWorld& w : worlds)
      hits += with.first_collision(w, -1).has_value();
    return hits;
  }
  // CPU seconds a query with `with`, over kPeerRounds sweeps.
  double seconds_per_query(const RobotCollisionRules& with) const {
    const double start = cpu_seconds();
    int hits = 0;
    for (int k = 0; k < kPeerRounds; ++k)
      hits += sweep(with);
    benchmark::DoNotOptimize(hits);
    return (cpu_seconds() - start) / (kPeerRounds * static_cast<double>(worlds.size()));
  }
};

void BM_FirstCollisionUr5Self(benchmark::State& state) {
  const Posed ur5(load_arm_model(
      std::string(VDT_TEST_DATA_DIR) + "/robots/ur5_description/urdf/ur5.urdf", {"tool0", {}}));
  const Posed rv_m1(load_robot_model("rv-m1"));
  // The same UR5 and worlds without the description: no self pairs.
  RobotModel bare = ur5.robot;
  bare.arm.reset();
  const RobotCollisionRules no_self(bare, ur5.worlds.front());
  const double rv_m1_s = rv_m1.seconds_per_query(*rv_m1.rules);
  const double no_self_s = ur5.seconds_per_query(no_self);
  // The benchmark's own loop, timed as the peers are (process CPU time).
  long queries = 0;
  const double start = cpu_seconds();
  for (auto _ : state) {
    benchmark::DoNotOptimize(ur5.sweep(*ur5.rules));
    queries += static_cast<long>(ur5.worlds.size());
  }
  const double self_s = (cpu_seconds() - start) / static_cast<double>(queries);
  state.counters["self_pairs"] = ur5.self_pairs;
  state.counters["ur5_us"] = 1e6 * self_s;
  state.counters["ur5_without_self_us"] = 1e6 * no_self_s;
  state.counters["rv_m1_us"] = 1e6 * rv_m1_s;
  state.counters["ratio_to_without_self"] = self_s / no_self_s;
  state.counters["ratio_to_rv_m1"] = self_s / rv_m1_s;
}
BENCHMARK(BM_FirstCollisionUr5Self)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
