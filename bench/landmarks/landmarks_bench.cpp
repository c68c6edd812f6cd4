// BM_LandmarksToSample: a parsed MediaPipe or WebXR frame to a HandSample
// (palm pose, 15 flex values, webcam depth, workspace mapping), against the
// goal of 5 us a frame (goal_ratio = goal / measured CPU time: above 1
// meets it).
// BM_LandmarkMessageToSample: the same frame from its JSON text through the
// stream's gate, as the browser source does it, for the share of parsing.

#include <benchmark/benchmark.h>

#include <time.h>

#include <sstream>

#include "support/landmark_builder.hpp"
#include "vdt/hand/landmarks.hpp"
#include "vdt/hand/stream.hpp"

namespace {

using namespace vdt;

// This thread's CPU time [s]: the figure on a machine shared with other work.
double thread_cpu_seconds() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Goal for one frame [s] (issue 13: under 5 us, a 1/3000 of a 60 Hz frame).
constexpr double kFrameGoal = 5e-6;
// Frames in the ring fed to the mapper: a hand closing and moving.
constexpr int kFrames = 64;

std::vector<std::string> frame_texts(bool webxr) {
  std::vector<std::string> out;
  for (int i = 0; i < kFrames; ++i) {
    const double t = 10.0 + i / 60.0, s = static_cast<double>(i) / kFrames;
    const Isometry3d X =
        make_pose(Vector3d(0.02 * s, 0, 0)) *
        (webxr ? make_pose(Vector3d(0, 1.2, -0.4)) : test::palm_facing_camera(0.5));
    out.push_back(webxr ? test::webxr_message(t, X, test::uniform_flex(s))
                        : test::mediapipe_message(t, X, test::uniform_flex(s)));
  }
  return out;
}

// Per-frame CPU time and its ratio to the goal, from the CPU time the loop took.
void report(benchmark::State& state, double cpu_seconds) {
  const double per_frame = cpu_seconds / static_cast<double>(state.iterations());
  state.counters["us_per_frame"] = per_frame * 1e6;
  state.counters["goal_ratio"] = kFrameGoal / per_frame;
}

void BM_LandmarksToSample(benchmark::State& state) {
  std::vector<hand::LandmarkMessage> frames;
  for (const std::string& text : frame_texts(state.range(0) == 1))
    frames.push_back(*hand::parse_landmark_message(text).message);
  hand::CalibrationParams calibration;
  calibration.duration = 0;  // calibrated by the first frame
  hand::LandmarkMapper mapper(make_pose(Vector3d(0.25, 0, 0.3)), {}, calibration);
  size_t i = 0;
  const double start = thread_cpu_seconds();
  for (auto _ : state) {
    auto sample = mapper.map(frames[i++ % frames.size()]);
    benchmark::DoNotOptimize(sample);
  }
  report(state, thread_cpu_seconds() - start);
  state.SetLabel(state.range(0) == 1 ? "webxr" : "mediapipe");
}
BENCHMARK(BM_LandmarksToSample)->Arg(0)->Arg(1);

void BM_LandmarkMessageToSample(benchmark::State& state) {
  const std::vector<std::string> texts = frame_texts(state.range(0) == 1);
  hand::CalibrationParams calibration;
  calibration.duration = 0;
  hand::LandmarkMapper mapper(make_pose(Vector3d(0.25, 0, 0.3)), {}, calibration);
  hand::StreamGate gate;
  double t_shift = 0;
  size_t i = 0;
  const double start = thread_cpu_seconds();
  for (auto _ : state) {
    hand::LandmarkMessage m = *hand::parse_landmark_message(texts[i % texts.size()]).message;
    m.t += t_shift;  // times keep increasing over the ring's passes
    if (++i % texts.size() == 0)
      t_shift += 10.0;
    auto sample = mapper.map(m);
    std::ostringstream line;
    hand::TraceWriter writer(line);
    writer.write_header();
    writer.write(*sample);
    const std::string text = line.str();
    benchmark::DoNotOptimize(gate.accept(text.substr(text.find('\n') + 1)));
  }
  report(state, thread_cpu_seconds() - start);
  state.SetLabel(state.range(0) == 1 ? "webxr" : "mediapipe");
}
BENCHMARK(BM_LandmarkMessageToSample)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
