// BM_LiveLatency: a sender at 240 Hz on loopback (the bundled pick-and-place
// trace, looped); median and 99th percentile from a datagram's send to the
// session state that uses it (/0: vdt::run_live_teaching in this process),
// and to the end of the `vdt gui` frame that shows it (/1: the window's own
// figures, --report-fps). Goal (issue 12): median under 1 ms to the state; to
// the screen no more than one frame (16.7 ms at 60 fps) plus the filter's lag.
//
// BM_LiveThroughput/R: R samples a second for one second, received and taught
// (pick-and-place scene, One Euro filter on); reports the rate taught and the
// samples lost. Goal: at least 10 000 a second without a drop.

#include <benchmark/benchmark.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "vdt/hand/sample_source.hpp"
#include "vdt/teach/live.hpp"
#include "vdt/world/scene.hpp"

namespace {

using namespace vdt;
using hand::LiveClock;

constexpr double kTrackerRate = 240.0;            // Hz, the sender
constexpr double kFrameBudgetMs = 1000.0 / 60.0;  // one frame at 60 fps
constexpr double kStateGoalMs = 1.0;
constexpr double kThroughputGoal = 10000.0;  // samples a second

const std::string kScene = std::string(VDT_SOURCE_DIR) + "/scenes/pick_and_place.json";
const std::string kTrace = std::string(VDT_SOURCE_DIR) + "/scenes/pick_and_place.trace.jsonl";

// Sample i of the looped trace at t = i / rate, as a stream line.
class LoopedTrace {
 public:
  LoopedTrace() : samples_(hand::read_trace_file(kTrace)), writer_(line_) {
    writer_.write_header();
  }
  std::string line(long i, double rate) {
    hand::HandSample s = samples_[static_cast<size_t>(i) % samples_.size()];
    s.t = static_cast<double>(i) / rate;
    line_.str("");
    writer_.write(s);
    std::string text = line_.str();
    text.pop_back();
    return text;
  }

 private:
  std::vector<hand::HandSample> samples_;
  std::ostringstream line_;
  hand::TraceWriter writer_;
};

double ns_to_ms(std::int64_t ns) {
  return static_cast<double>(ns) * 1e-6;
}
std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(LiveClock::now().time_since_epoch())
      .count();
}

// Sends `n` samples (n < 0: until `stop`) at `rate`, noting each send time.
void send_paced(const std::string& uri, double rate, long n,
                std::vector<std::atomic<std::int64_t>>* sent, const std::atomic<bool>& stop) {
  LoopedTrace trace;
  hand::UdpSender sender(uri);
  const auto start = LiveClock::now();
  for (long i = 0; (n < 0 || i < n) && !stop.load(); ++i) {
    std::this_thread::sleep_until(start +
                                  std::chrono::nanoseconds(static_cast<long>(i * 1e9 / rate)));
    const std::string line = trace.line(i, rate);
    if (sent != nullptr && i < static_cast<long>(sent->size()))
      (*sent)[static_cast<size_t>(i)].store(now_ns());
    sender.send(line);
  }
}

double percentile(std::vector<double> v, double p) {
  if (v.empty())
    return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size())))];
}

std::unique_ptr<TeachSession> pick_and_place_session() {
  Scene scene = load_scene(kScene);
  RobotModel robot = load_scene_robot(scene);
  TeachOptions options;
  options.filter = true;
  return std::make_unique<TeachSession>(std::move(robot), std::move(scene), options);
}

// In this process: datagram sent -> run_live_teaching has stepped the session.
void latency_to_state(benchmark::State& state) {
  const long n = static_cast<long>(3 * kTrackerRate);
  for (auto _ : state) {
    auto session = pick_and_place_session();
    auto source = hand::open_sample_source("udp://127.0.0.1:0");
    std::vector<std::atomic<std::int64_t>> sent(static_cast<size_t>(n));
    std::vector<double> from_send, from_arrival;
    std::atomic<bool> stop{false};
    std::thread sender([&] { send_paced(source->describe(), kTrackerRate, n, &sent, stop); });
    LiveTeachOptions options;
    options.idle_timeout = 0.5;
    const LiveTeachResult r = run_live_teaching(
        *session, *source, options, stop,
        [&](const hand::LiveSample& s, LiveClock::time_point stepped) {
          const long i = std::lround(s.sample.t * kTrackerRate);
          const std::int64_t stepped_ns =
              std::chrono::duration_cast<std::chrono::nanoseconds>(stepped.time_since_epoch())
                  .count();
          from_send.push_back(ns_to_ms(stepped_ns - sent[static_cast<size_t>(i)].load()));
          from_arrival.push_back(
              std::chrono::duration<double, std::milli>(stepped - s.arrival).count());
        });
    sender.join();
    state.counters["median_ms"] = percentile(from_send, 0.5);
    state.counters["p99_ms"] = percentile(from_send, 0.99);
    state.counters["arrival_median_ms"] = percentile(from_arrival, 0.5);
    state.counters["arrival_p99_ms"] = percentile(from_arrival, 0.99);
    state.counters["samples"] = static_cast<double>(r.counts.used);
    state.counters["lost"] = static_cast<double>(n - static_cast<long>(r.counts.used));
    state.counters["goal_ratio"] = kStateGoalMs / percentile(from_send, 0.5);
  }
}

// A free loopback UDP port (bound and released; a benchmark may take the race).
int free_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

// The window: its own figures of arrival -> state and arrival -> frame shown.
void latency_to_screen(benchmark::State& state) {
  for (auto _ : state) {
    const std::string uri = "udp://127.0.0.1:" + std::to_string(free_port());
    const std::string xvfb =
        std::getenv("DISPLAY") ? "" : "xvfb-run -a -s '-screen 0 1600x1000x24' ";
    const std::string cmd = xvfb + VDT_CLI_PATH + std::string(" gui --scene ") + kScene +
                            " --input " + uri + " --frames 300 --size 1280x720 --report-fps";
    std::atomic<bool> stop{false};
    std::thread sender([&] { send_paced(uri, kTrackerRate, -1, nullptr, stop); });
    FILE* pipe = ::popen(cmd.c_str(), "r");
    std::string out;
    char buf[4096];
    while (pipe != nullptr && std::fgets(buf, sizeof buf, pipe) != nullptr)
      out += buf;
    if (pipe != nullptr)
      ::pclose(pipe);
    stop = true;
    sender.join();
    const auto j = nlohmann::json::parse(out.substr(out.find('{')), nullptr, false);
    if (j.is_discarded() || !j.contains("live")) {
      state.SkipWithError(("no --report-fps line from vdt gui: " + out).c_str());
      return;
    }
    const auto& live = j["live"];
    state.counters["fps"] = j["mean_fps"].get<double>();
    state.counters["state_median_ms"] = live["latency_state_ms"]["median"].get<double>();
    state.counters["screen_median_ms"] = live["latency_screen_ms"]["median"].get<double>();
    state.counters["screen_p99_ms"] = live["latency_screen_ms"]["p99"].get<double>();
    state.counters["dropped"] = live["dropped"].get<double>();
    state.counters["frame_budget_ratio"] =
        kFrameBudgetMs / live["latency_screen_ms"]["median"].get<double>();
  }
}

void BM_LiveLatency(benchmark::State& state) {
  if (state.range(0) == 0)
    latency_to_state(state);
  else
    latency_to_screen(state);
}
BENCHMARK(BM_LiveLatency)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_LiveThroughput(benchmark::State& state) {
  const double rate = static_cast<double>(state.range(0));
  const long n = static_cast<long>(rate);  // one second of samples
  for (auto _ : state) {
    auto session = pick_and_place_session();
    auto source = hand::open_sample_source("udp://127.0.0.1:0");
    std::atomic<bool> stop{false};
    LiveClock::time_point first{}, last{};
    std::thread sender([&] { send_paced(source->describe(), rate, n, nullptr, stop); });
    LiveTeachOptions options;
    options.idle_timeout = 0.5;
    const LiveTeachResult r = run_live_teaching(
        *session, *source, options, stop, [&](const hand::LiveSample&, LiveClock::time_point at) {
          if (first == LiveClock::time_point{})
            first = at;
          last = at;
        });
    sender.join();
    const double seconds = std::chrono::duration<double>(last - first).count();
    const double taught = static_cast<double>(r.counts.used);
    state.counters["sent"] = static_cast<double>(n);
    state.counters["taught"] = taught;
    state.counters["lost"] = static_cast<double>(n) - taught;
    state.counters["taught_per_s"] = seconds > 0 ? (taught - 1) / seconds : 0;
    state.counters["goal_ratio"] = (seconds > 0 ? (taught - 1) / seconds : 0) / kThroughputGoal;
  }
}
BENCHMARK(BM_LiveThroughput)
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(20000)
    ->Arg(40000)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
