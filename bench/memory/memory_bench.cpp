// BM_MemoryPerWaypoint: the memory teaching, verification and refinement keep
// per waypoint (issue 18: at most 300 bytes). Each command runs as `vdt` in a
// child process on a trace of kShortSamples and of kLongSamples samples; the
// figure is the growth of the child's peak resident set (wait4's ru_maxrss)
// between the two, divided by the growth in waypoints, so fixed costs (the
// libraries, the robot, the scene) do not count. The trace is a slow circle
// with the arm bound, so nearly every sample records a waypoint. The ratio to
// the goal is printed; above 1 the goal is not met.
//
//   bench_memory [--benchmark_filter=...]   (VDT_MEMORY_BENCH_SCALE=0.1 for a quick run)

#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "vdt/core/json_reader.hpp"
#include "vdt/core/units.hpp"
#include "vdt/hand/trace.hpp"
#include "vdt/robot/kinematics.hpp"

namespace {

using namespace vdt;
namespace fs = std::filesystem;

constexpr long kShortSamples = 100'000;
constexpr long kLongSamples = 1'000'000;
constexpr double kGoalBytesPerWaypoint = 300;   // issue 18
constexpr double kTrackerPeriod = 1.0 / 240.0;  // 240 Hz tracker [s]
constexpr double kBytesPerKiB = 1024;           // ru_maxrss is in KiB (Linux)

struct ChildRun {
  int exit_code = -1;
  double peak_rss_bytes = 0;
  std::string out;
};

// Runs `vdt ARGS` with stdout to a file; returns its exit code and peak RSS.
ChildRun run_vdt(const std::vector<std::string>& args, const fs::path& out_file) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    static std::string cli = VDT_CLI_PATH;
    argv.push_back(cli.data());
    for (const std::string& a : args)
      argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (!std::freopen(out_file.c_str(), "w", stdout))
      ::_exit(127);
    ::execv(cli.c_str(), argv.data());
    ::_exit(127);
  }
  int status = 0;
  rusage usage{};
  ::wait4(pid, &status, 0, &usage);
  ChildRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.peak_rss_bytes = static_cast<double>(usage.ru_maxrss) * kBytesPerKiB;
  std::ifstream in(out_file);
  std::getline(in, r.out);
  return r;
}

// The scene: one cube far from the hand, the hand pointing down 100 mm above the table.
void write_scene(const fs::path& path, const Joints& q0) {
  Json joints = Json::array();
  for (double q : q0)
    joints.push_back(rad_to_deg(q));
  const Json scene = {{"format", "vdt-scene"},
                      {"version", 1},
                      {"units", {{"length", "mm"}, {"angle", "deg"}}},
                      {"robot", {{"model", "rv-m1"}, {"joints", joints}}},
                      {"objects",
                       {{{"name", "cube"},
                         {"shape", "box"},
                         {"size", {25, 25, 25}},
                         {"position", {-250, 250, 0}}}}}};
  std::ofstream(path) << scene.dump(2);
}

// `samples` samples of a slow circle with the grasp gesture held, streamed to disk.
void write_trace(const fs::path& path, long samples, const RobotModel& robot, const Joints& q0) {
  std::ofstream file(path, std::ios::binary);
  hand::TraceWriter writer(file);
  writer.write_header({"bench_memory", ""});
  const Isometry3d X_WT0 = tool_pose(robot, q0);
  const Isometry3d X_WP0 = X_WT0 * robot.X_FT().inverse() * make_pose(Vector3d(0.03, 0, 0));
  hand::HandSample s;
  s.flex_count = 5;
  s.flex.fill(0.9);
  for (long i = 1; i <= samples; ++i) {
    s.t = i * kTrackerPeriod;
    const double a = 0.5 * s.t;
    s.X_WP = make_pose(Vector3d(0.08 * std::sin(a), 0.04 * (1 - std::cos(a)), 0)) * X_WP0;
    writer.write(s);
  }
}

struct Figures {
  double rss = 0;
  long waypoints = 0;
};

// Peak RSS of teach, verify and refine on a trace of `samples` samples.
std::map<std::string, Figures> measure(long samples, const fs::path& dir) {
  const RobotModel robot = load_robot_model("rv-m1");
  const IkResult ik = solve_ik(robot, Pose5{Vector3d(0.0, 0.30, 0.10), -kPi / 2, 0}, Joints{});
  const fs::path scene = dir / "scene.json", trace = dir / "trace.jsonl";
  const fs::path program = dir / "program.json", refined = dir / "refined.json";
  write_scene(scene, ik.q);
  write_trace(trace, samples, robot, ik.q);
  std::map<std::string, Figures> f;
  const ChildRun teach = run_vdt({"teach", "-q", "--scene", scene.string(), "--input",
                                  trace.string(), "--out", program.string()},
                                 dir / "teach.out");
  if (teach.exit_code != 0)
    return {};
  const long waypoints = nlohmann::json::parse(teach.out)["waypoints"].get<long>();
  f["teach"] = {teach.peak_rss_bytes, waypoints};
  const ChildRun verify = run_vdt({"verify", program.string()}, dir / "verify.out");
  f["verify"] = {verify.peak_rss_bytes, waypoints};
  const ChildRun refine =
      run_vdt({"refine", program.string(), "-o", refined.string()}, dir / "refine.out");
  f["refine"] = {refine.exit_code == 0 ? refine.peak_rss_bytes : 0, waypoints};
  fs::remove(trace);
  fs::remove(program);
  fs::remove(refined);
  return f;
}

std::map<std::string, double> g_bytes_per_waypoint;

void BM_MemoryPerWaypoint(benchmark::State& state) {
  const char* scale_env = std::getenv("VDT_MEMORY_BENCH_SCALE");
  const double scale = scale_env ? std::atof(scale_env) : 1.0;
  const fs::path dir =
      fs::temp_directory_path() / ("vdt_bench_memory_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::map<std::string, Figures> short_run, long_run;
  for (auto _ : state) {
    short_run = measure(static_cast<long>(kShortSamples * scale), dir);
    long_run = measure(static_cast<long>(kLongSamples * scale), dir);
  }
  fs::remove_all(dir);
  if (short_run.empty() || long_run.empty()) {
    state.SkipWithError("vdt teach failed");
    return;
  }
  for (const char* op : {"teach", "verify", "refine"}) {
    const Figures a = short_run[op], b = long_run[op];
    const double per_waypoint = (b.rss - a.rss) / static_cast<double>(b.waypoints - a.waypoints);
    g_bytes_per_waypoint[op] = per_waypoint;
    state.counters[std::string(op) + "_B_per_waypoint"] = per_waypoint;
    state.counters[std::string(op) + "_peak_MB"] = b.rss / 1e6;
  }
  state.counters["waypoints_short"] = static_cast<double>(short_run["teach"].waypoints);
  state.counters["waypoints_long"] = static_cast<double>(long_run["teach"].waypoints);
}
BENCHMARK(BM_MemoryPerWaypoint)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  for (const auto& [op, bytes] : g_bytes_per_waypoint)
    std::printf("%s: %.0f bytes of peak RSS per waypoint (goal %.0f): budget_ratio %.2f\n",
                op.c_str(), bytes, kGoalBytesPerWaypoint, bytes / kGoalBytesPerWaypoint);
  benchmark::Shutdown();
  return 0;
}
