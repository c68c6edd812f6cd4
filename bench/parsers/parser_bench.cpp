// BM_ParserPerMB/<format>: peak memory and time per MB of each input format
// at 1 MB and 60 MB (issue 27: every parser's memory and time linear in its
// input and bounded by its caps). Each parse runs in a child process, so its
// peak resident set (wait4's ru_maxrss) is its own; the inputs are written
// to a temporary folder first. Counters, per format:
//   peak_1MB_MiB, peak_60MB_MiB   the child's peak resident set
//   s_per_MB_1MB, s_per_MB_60MB   wall time per MB of input
//   time_linearity                s_per_MB at 60 MB over s_per_MB at 1 MB (about 1: linear)
//   peak_budget_ratio             peak at 60 MB over the format's budget (at most 1)
// Budgets: 512 MiB for meshes (the 8 M-face OBJ), 200 MiB for a trace of bad
// lines skipped (--skip-bad-lines over 2 M lines), 1 GiB for a program.
//
// BM_ParserCase/<case>: the issue's own inputs, one size each, against their
// budgets: 2 M skipped trace lines (4 MB, 200 MiB), the 8 M-face OBJ (64 MB,
// 512 MiB) and an OBJ face of 100 000 indices (refused within 3 s).
// Counters: peak_MiB, seconds, s_per_MB, peak_budget_ratio and
// time_budget_ratio (at most 1 each).
//
//   bench_parsers [--benchmark_filter=...]

#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "vdt/core/error.hpp"
#include "vdt/hand/trace.hpp"
#include "vdt/program/program_io.hpp"
#include "vdt/robot/kinematics.hpp"
#include "vdt/world/mesh.hpp"

namespace {

using namespace vdt;
namespace fs = std::filesystem;

constexpr double kBytesPerMB = 1e6;
constexpr double kBytesPerMiB = 1024.0 * 1024.0;
constexpr double kBytesPerKiB = 1024;  // ru_maxrss is in KiB (Linux)
constexpr size_t kSmallBytes = 1'000'000;
constexpr size_t kLargeBytes = 60'000'000;
constexpr double kMeshBudgetMiB = 512;
constexpr double kTraceBudgetMiB = 200;
constexpr double kProgramBudgetMiB = 1024;
constexpr size_t kSkippedLines = 2'000'000;    // issue 27: --skip-bad-lines over 2 M lines
constexpr size_t kObjFaces = 8'000'000;        // issue 27: the 8 M-face OBJ (61 MiB)
constexpr size_t kLongFaceIndices = 100'000;   // issue 27: an OBJ face of 100k indices
constexpr double kLongFaceBudgetS = 3;         // issue 27: refused within 3 s
constexpr double kNoTimeBudgetS = 0;           // a case with a memory budget only

// A temporary folder, removed at the end.
struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("vdt_bench_parsers_" + std::to_string(::getpid()));
  Scratch() { fs::create_directories(dir); }
  ~Scratch() { fs::remove_all(dir); }
};

// Writes `line(i)` for i = 0, 1, ... after `head` until the file has `bytes`.
void write_file(const fs::path& path, const std::string& head, size_t bytes,
                const std::function<std::string(size_t)>& line) {
  std::ofstream out(path, std::ios::binary);
  out << head;
  size_t written = head.size();
  for (size_t i = 0; written < bytes; ++i) {
    const std::string l = line(i);
    out << l;
    written += l.size();
  }
}

// A program of waypoints along a slow joint path, saved until it has `bytes`.
void write_program(const fs::path& path, size_t bytes) {
  const RobotModel model = load_robot_model("rv-m1");
  Program p;
  p.robot_name = model.name;
  p.tool_length = model.dims.tool_length;
  constexpr size_t kBytesPerWaypoint = 230;  // about, as saved
  for (size_t i = 0; i < bytes / kBytesPerWaypoint; ++i) {
    Waypoint w;
    w.t = 0.01 * static_cast<double>(i);
    w.q = {0.3, 0.6, -1.0, -0.5, 0.1 * std::sin(w.t)};
    w.pose = tool_pose5(model, w.q);
    w.opening = 0.03;
    p.waypoints.push_back(w);
  }
  save_program(path.string(), p);
}

struct ParseRun {
  double peak_mib = 0;
  double seconds = 0;
};

// Runs `parse` in a child process; its peak memory and the wall time.
ParseRun run_in_child(const std::function<void()>& parse) {
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    try {
      parse();
    } catch (const InputError&) {
      // A refusal is an outcome too: its cost is what is measured.
    }
    ::_exit(0);
  }
  int status = 0;
  rusage usage{};
  ::wait4(pid, &status, 0, &usage);
  ParseRun r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.peak_mib = static_cast<double>(usage.ru_maxrss) * kBytesPerKiB / kBytesPerMiB;
  return r;
}

// One format: writes its input at both sizes, parses each, reports.
void measure(benchmark::State& state, const std::string& extension, double budget_mib,
             const std::function<void(const fs::path&, size_t)>& write,
             const std::function<void(const fs::path&)>& parse) {
  const Scratch scratch;
  const fs::path small = scratch.dir / ("small" + extension);
  const fs::path large = scratch.dir / ("large" + extension);
  write(small, kSmallBytes);
  write(large, kLargeBytes);
  const double small_mb = static_cast<double>(fs::file_size(small)) / kBytesPerMB;
  const double large_mb = static_cast<double>(fs::file_size(large)) / kBytesPerMB;
  ParseRun a, b;
  for (auto _ : state) {
    a = run_in_child([&] { parse(small); });
    b = run_in_child([&] { parse(large); });
    state.SetIterationTime(a.seconds + b.seconds);
  }
  state.counters["peak_1MB_MiB"] = a.peak_mib;
  state.counters["peak_60MB_MiB"] = b.peak_mib;
  state.counters["s_per_MB_1MB"] = a.seconds / small_mb;
  state.counters["s_per_MB_60MB"] = b.seconds / large_mb;
  state.counters["time_linearity"] = (b.seconds / large_mb) / (a.seconds / small_mb);
  state.counters["peak_budget_ratio"] = b.peak_mib / budget_mib;
}

// One of the inputs: writes it, parses it once in a child, reports
// against its budgets (`budget_s` 0: none).
void measure_case(benchmark::State& state, const std::string& extension, double budget_mib,
                  double budget_s, const std::function<void(const fs::path&)>& write,
                  const std::function<void(const fs::path&)>& parse) {
  const Scratch scratch;
  const fs::path input = scratch.dir / ("case" + extension);
  write(input);
  const double mb = static_cast<double>(fs::file_size(input)) / kBytesPerMB;
  ParseRun r;
  for (auto _ : state) {
    r = run_in_child([&] { parse(input); });
    state.SetIterationTime(r.seconds);
  }
  state.counters["MB"] = mb;
  state.counters["peak_MiB"] = r.peak_mib;
  state.counters["seconds"] = r.seconds;
  state.counters["s_per_MB"] = r.seconds / mb;
  state.counters["peak_budget_ratio"] = r.peak_mib / budget_mib;
  if (budget_s > 0)
    state.counters["time_budget_ratio"] = r.seconds / budget_s;
}

// `count` lines of `line` after `head`.
void write_lines(const fs::path& path, const std::string& head, size_t count,
                 const std::string& line) {
  std::ofstream out(path, std::ios::binary);
  out << head;
  for (size_t i = 0; i < count; ++i)
    out << line;
}

const InputLocation kWhere{"bench"};
const std::string kTraceHeader =
    "{\"format\": \"vdt-hand-trace\", \"version\": 1, \"units\": "
    "{\"length\": \"mm\", \"angle\": \"deg\"}}\n";
const std::string kObjTetrahedron = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";

void read_mesh(const fs::path& p) {
  load_triangle_mesh(p.string(), 1.0, kWhere, "bench");
}

void BM_ParserPerMB_TraceBadLines(benchmark::State& state) {
  measure(
      state, ".jsonl", kTraceBudgetMiB,
      [](const fs::path& p, size_t bytes) {
        write_file(p, kTraceHeader, bytes, [](size_t) { return std::string("x\n"); });
      },
      [](const fs::path& p) { hand::read_trace_file(p.string(), true); });
}

void BM_ParserPerMB_ObjFaces(benchmark::State& state) {
  measure(
      state, ".obj", kMeshBudgetMiB,
      [](const fs::path& p, size_t bytes) {
        write_file(p, kObjTetrahedron, bytes,
                   [](size_t i) { return i % 2 ? std::string("f 1 2 3\n") : "f 1 3 4\n"; });
      },
      read_mesh);
}

void BM_ParserPerMB_StlAscii(benchmark::State& state) {
  measure(
      state, ".stl", kMeshBudgetMiB,
      [](const fs::path& p, size_t bytes) {
        write_file(p, "solid bench\n", bytes, [](size_t i) {
          const std::string x = std::to_string(i % 1000);
          return "facet normal 0 0 1\n outer loop\n  vertex " + x + " 0 0\n  vertex " + x +
                 " 1 0\n  vertex " + x + " 0 1\n endloop\nendfacet\n";
        });
      },
      read_mesh);
}

// Binary STL: an 80-byte header, the triangle count, 50 bytes a triangle.
void write_binary_stl(const fs::path& path, size_t bytes) {
  constexpr size_t kHeaderBytes = 84, kTriangleBytes = 50;
  const auto triangles = static_cast<std::uint32_t>((bytes - kHeaderBytes) / kTriangleBytes);
  std::ofstream out(path, std::ios::binary);
  out << std::string(80, ' ');
  out.write(reinterpret_cast<const char*>(&triangles), sizeof triangles);
  for (std::uint32_t i = 0; i < triangles; ++i) {
    const float x = static_cast<float>(i % 1000);
    const float t[12] = {0, 0, 1, x, 0, 0, x, 1, 0, x, 0, 1};  // normal, three corners
    out.write(reinterpret_cast<const char*>(t), sizeof t);
    out.write("\0\0", 2);  // attribute byte count
  }
}

void BM_ParserPerMB_StlBinary(benchmark::State& state) {
  measure(state, ".stl", kMeshBudgetMiB, write_binary_stl, read_mesh);
}

void BM_ParserPerMB_Program(benchmark::State& state) {
  measure(state, ".json", kProgramBudgetMiB, write_program,
          [](const fs::path& p) { load_program(p.string()); });
}

void BM_ParserCase_Trace2MSkippedLines(benchmark::State& state) {
  measure_case(
      state, ".jsonl", kTraceBudgetMiB, kNoTimeBudgetS,
      [](const fs::path& p) { write_lines(p, kTraceHeader, kSkippedLines, "x\n"); },
      [](const fs::path& p) { hand::read_trace_file(p.string(), true); });
}

void BM_ParserCase_Obj8MFaces(benchmark::State& state) {
  measure_case(
      state, ".obj", kMeshBudgetMiB, kNoTimeBudgetS,
      [](const fs::path& p) { write_lines(p, kObjTetrahedron, kObjFaces, "f 1 2 3\n"); },
      read_mesh);
}

void BM_ParserCase_ObjFace100kIndices(benchmark::State& state) {
  measure_case(
      state, ".obj", kMeshBudgetMiB, kLongFaceBudgetS,
      [](const fs::path& p) {
        std::string face = "f";
        for (size_t i = 0; i < kLongFaceIndices; ++i) {
          face += ' ';
          face += std::to_string(i % 4 + 1);
        }
        write_lines(p, kObjTetrahedron, 1, face + "\n");
      },
      read_mesh);
}

}  // namespace

BENCHMARK(BM_ParserPerMB_TraceBadLines)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_ParserPerMB_ObjFaces)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_ParserPerMB_StlAscii)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_ParserPerMB_StlBinary)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_ParserPerMB_Program)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_ParserCase_Trace2MSkippedLines)
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK(BM_ParserCase_Obj8MFaces)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_ParserCase_ObjFace100kIndices)
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_MAIN();
