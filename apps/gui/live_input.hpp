#pragma once
/// A live device driving the window's hand (`vdt gui --input URI`): each frame
/// takes the samples that have arrived from a hand::SampleSource, and keeps
/// the figures of the status panel: source, sample rate, drops by reason and
/// latency (arrival to the session state that uses a sample, and to the end
/// of the frame that shows it). A source with a page (the browser) is shown
/// the session there too, as `vdt teach --live browser` shows it
/// (viz::PagePublisher). No window or GL here, so it is tested alone.

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vdt/hand/sample_source.hpp"
#include "vdt/viz/page_messages.hpp"

namespace vdt::gui {

/// Median and 99th percentile of recent latencies [s]; 0 before any.
struct LatencyFigures {
  double median = 0;
  double p99 = 0;
  size_t count = 0;  ///< latencies they are taken over
};

/// What the status panel shows of the live input.
struct LiveStatus {
  std::string source;         ///< e.g. "udp://127.0.0.1:5005"
  double rate_hz = 0;         ///< samples used over the last second [Hz]
  hand::SourceCounts counts;  ///< received, used, dropped by reason
  LatencyFigures to_state;    ///< arrival -> session stepped
  LatencyFigures to_frame;    ///< arrival -> frame shown
  bool stale = true;          ///< no sample for more than the stream's 0.25 s gap
};

/// The window's live source and its figures.
class LiveInput {
 public:
  /// Takes an opened source.
  explicit LiveInput(std::unique_ptr<hand::SampleSource> source);

  /// Hands every sample that has arrived to `step` (at once, never waiting;
  /// for at most 10 ms, the rest waits for the next call), noting when each
  /// was stepped; returns how many.
  size_t poll(const std::function<void(const hand::LiveSample&)>& step);
  /// The frame that shows the samples polled since the last call has been
  /// drawn at `shown`.
  void frame_shown(hand::LiveClock::time_point shown);
  /// Shows `session` on the source's page, when it has one: its scene and
  /// state messages, sent again only when the session changed (a sample, an
  /// undo, a new session, recording turned on or off). `recording` is shown
  /// in the status strip.
  void show(const TeachSession& session, bool recording);
  /// The figures now.
  LiveStatus status() const;
  const hand::SampleSource& source() const { return *source_; }
  /// The source's page (the browser's), or null.
  hand::PageLink* page() { return source_->page(); }

 private:
  std::unique_ptr<hand::SampleSource> source_;
  std::deque<hand::LiveClock::time_point> recent_;  // uses within the last second
  std::vector<double> to_state_, to_frame_;         // rings of latencies [s]
  size_t next_state_ = 0, next_frame_ = 0;
  std::vector<hand::LiveClock::time_point> unshown_;  // arrivals not yet on screen
  hand::LiveClock::time_point last_use_{};
  // The page's publisher (made at the first show) and what it showed last.
  std::optional<viz::PagePublisher> publisher_;
  struct Shown {
    const TeachSession* session = nullptr;
    int samples = -1;
    size_t waypoints = 0, events = 0;
    bool recording = false;
    bool operator==(const Shown&) const = default;
  } shown_;
};

/// Median and 99th percentile of `values` (copied; order kept).
LatencyFigures latency_figures(std::vector<double> values);

}  // namespace vdt::gui
