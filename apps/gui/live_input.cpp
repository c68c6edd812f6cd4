#include "live_input.hpp"

#include <algorithm>
#include <chrono>

namespace vdt::gui {

namespace {

// Latencies kept for the figures (about 2 s of a 240 Hz tracker).
constexpr size_t kLatencyWindow = 512;
// The rate is counted over this window [s].
constexpr double kRateWindow = 1.0;
// No sample for longer than the stream's gap rule means the input is stale [s]
// (docs/hand.md: a gap over 0.25 s restarts the filter).
constexpr double kStaleAfter = 0.25;
// The longest a frame spends stepping live samples [s]: a sender faster than
// the session cannot freeze the window (the rest waits for the next frame).
constexpr double kPollBudget = 0.010;

double seconds(hand::LiveClock::duration d) {
  return std::chrono::duration<double>(d).count();
}

void push_ring(std::vector<double>& ring, size_t& next, double value) {
  if (ring.size() < kLatencyWindow) {
    ring.push_back(value);
    return;
  }
  ring[next] = value;
  next = (next + 1) % kLatencyWindow;
}

}  // namespace

LatencyFigures latency_figures(std::vector<double> values) {
  LatencyFigures f;
  f.count = values.size();
  if (values.empty())
    return f;
  std::sort(values.begin(), values.end());
  f.median = values[values.size() / 2];
  f.p99 = values[std::min(values.size() - 1, values.size() * 99 / 100)];
  return f;
}

LiveInput::LiveInput(std::unique_ptr<hand::SampleSource> source) : source_(std::move(source)) {}

size_t LiveInput::poll(const std::function<void(const hand::LiveSample&)>& step) {
  size_t n = 0;
  const auto start = hand::LiveClock::now();
  while (seconds(hand::LiveClock::now() - start) < kPollBudget) {
    auto s = source_->next(0);
    if (!s)
      break;
    step(*s);
    const auto stepped = hand::LiveClock::now();
    push_ring(to_state_, next_state_, seconds(stepped - s->arrival));
    unshown_.push_back(s->arrival);
    recent_.push_back(stepped);
    last_use_ = stepped;
    ++n;
  }
  // Forget uses older than the rate window.
  const auto now = hand::LiveClock::now();
  while (!recent_.empty() && seconds(now - recent_.front()) > kRateWindow)
    recent_.pop_front();
  return n;
}

void LiveInput::frame_shown(hand::LiveClock::time_point shown) {
  for (const auto& arrival : unshown_)
    push_ring(to_frame_, next_frame_, seconds(shown - arrival));
  unshown_.clear();
}

void LiveInput::show(const TeachSession& session, bool recording) {
  hand::PageLink* page = source_->page();
  if (page == nullptr)
    return;
  const Shown now{&session, session.counters().samples, session.program().waypoints.size(),
                  session.program().events.size(), recording};
  if (publisher_ && now == shown_)
    return;
  if (!publisher_)
    publisher_.emplace(*page, session);
  publisher_->publish(session, recording);
  shown_ = now;
}

LiveStatus LiveInput::status() const {
  LiveStatus s;
  s.source = source_->describe();
  s.rate_hz = static_cast<double>(recent_.size()) / kRateWindow;
  s.counts = source_->counts();
  s.to_state = latency_figures(to_state_);
  s.to_frame = latency_figures(to_frame_);
  s.stale = last_use_ == hand::LiveClock::time_point{} ||
            seconds(hand::LiveClock::now() - last_use_) > kStaleAfter;
  return s;
}

}  // namespace vdt::gui
