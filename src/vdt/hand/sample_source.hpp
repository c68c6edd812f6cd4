#pragma once
/// Live hand input: one interface over every device that drives the
/// operator's hand, opened from a URI (docs/hand.md, "Live input"):
///
/// - `udp://HOST:PORT`: listen for `vdt-hand-stream` datagrams (stream.hpp).
///   HOST must be a loopback address unless remote input is allowed, and
///   then every sample must carry the session's token. Port 0 picks a free one.
/// - `trace:FILE[?rate=R]`: a recorded trace, paced in real time at R times
///   its own speed (default 1).
/// - `spacemouse[?translation=MM_S&rotation=DEG_S]`: a 6-DoF mouse through
///   spacenavd (spacemouse.hpp), sampled at kSpaceMouseSampleRate.
///
/// Samples keep their device time; the wall clock only says when they
/// arrived (for latency figures and the idle timeout), never what they mean.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vdt/core/file_rules.hpp"
#include "vdt/core/pose.hpp"
#include "vdt/hand/page_link.hpp"
#include "vdt/hand/spacemouse.hpp"
#include "vdt/hand/stream.hpp"
#include "vdt/hand/trace.hpp"

namespace vdt::hand {

using LiveClock = std::chrono::steady_clock;

/// How often the SpaceMouse source makes a sample [Hz] (spacenavd reports
/// motion only when it changes; the palm moves between reports).
inline constexpr double kSpaceMouseSampleRate = 100.0;

/// A sample and the wall-clock time it arrived (after parsing, before use).
struct LiveSample {
  HandSample sample;
  /// The trace line `sample` was parsed from (without a token): recording
  /// it gives a trace that teaches again bit for bit.
  std::string line;
  LiveClock::time_point arrival;
};

/// What a source has seen so far.
struct SourceCounts {
  std::uint64_t received = 0;  ///< messages (or device reports) received
  std::uint64_t used = 0;      ///< samples handed out
  StreamDrops drops;           ///< messages dropped, by reason
};

/// A live source of hand samples. Not thread-safe; one consumer.
class SampleSource {
 public:
  virtual ~SampleSource() = default;
  /// Waits at most `timeout_s` [s] for the next usable sample. nullopt when
  /// none came in time or the source is finished.
  virtual std::optional<LiveSample> next(double timeout_s) = 0;
  /// True once no sample will ever come (a trace at its end).
  virtual bool finished() const { return false; }
  /// The source for status lines, e.g. "udp://127.0.0.1:5005".
  virtual std::string describe() const = 0;
  /// Counts so far.
  virtual SourceCounts counts() const = 0;
  /// The pages this source serves (the browser source), to show the cell on
  /// and take commands from; null for a source without one.
  virtual PageLink* page() { return nullptr; }
};

/// How sources are opened.
struct SourceOptions {
  /// Allow a listener on a non-loopback address (then `token` is required).
  bool allow_remote = false;
  /// The session's token; samples must carry it when non-empty.
  std::string token;
  /// Where a device that integrates motion (SpaceMouse) starts the palm,
  /// and where the browser's calibration puts it.
  Isometry3d X_WP_start = Isometry3d::Identity();
  /// Browser: certificate and private key files (PEM) to serve https and
  /// wss instead of http and ws (a headset on the network); both or neither.
  std::string tls_cert, tls_key;
  /// Browser: the folder whose files the page may replay (`?replay=NAME`);
  /// empty: none.
  std::string replay_dir;
  /// Browser: receives the one line `{"url": "http://HOST:PORT/?token=..."}`
  /// once the server listens; when empty the line goes to stderr.
  std::function<void(const std::string&)> announce;
};

/// Opens the source named by `uri` (see the header comment). Throws
/// InputError (field "--input") for an unknown or malformed URI, a
/// non-loopback listener without `allow_remote`, remote input without a
/// token, a missing trace file, or a socket or daemon that cannot be opened.
std::unique_ptr<SampleSource> open_sample_source(const std::string& uri,
                                                 const SourceOptions& options = {});

/// A fresh random token (32 hex digits from the system's random device).
std::string make_session_token();

/// Whether `host` names a loopback address ("localhost", 127.x.x.x, ::1).
/// Throws InputError when it cannot be resolved.
bool is_loopback_host(const std::string& host);

/// A trace file as written: its header line, its sample lines (without line
/// endings) and the samples parsed from them.
struct TraceLines {
  std::string header;
  std::vector<std::string> lines;
  std::vector<HandSample> samples;
};

/// Reads a trace file with the trace's own line parser, keeping each line's
/// bytes. Throws InputError as read_trace_file does.
TraceLines read_trace_lines(const std::string& path);

/// Sends datagrams to one `udp://HOST:PORT`.
class UdpSender {
 public:
  /// Throws InputError when the URI is malformed or cannot be resolved.
  explicit UdpSender(const std::string& uri);
  ~UdpSender();
  UdpSender(const UdpSender&) = delete;
  UdpSender& operator=(const UdpSender&) = delete;
  /// Sends one datagram; false when the system refused it (e.g. no buffer).
  bool send(std::string_view bytes);

 private:
  int fd_ = -1;
};

/// What stream_trace sent.
struct StreamSendResult {
  std::uint64_t datagrams = 0;  ///< sample datagrams sent (the header not counted)
  std::uint64_t failed = 0;     ///< datagrams the system refused
  double duration_s = 0;        ///< device time covered [s]
};

/// Sends the trace file `path` to `sender` as a device would: first its
/// header, then one datagram per sample line, each when its time has come
/// (`rate` 2: twice as fast). The first pass sends the lines as written;
/// with `loop` later passes go on with shifted times (re-written by
/// TraceWriter) until `stop` is set. Throws InputError for a bad trace
/// (field "rate" for a rate that is not positive).
StreamSendResult stream_trace(const std::string& path, UdpSender& sender, double rate,
                              bool loop = false, const std::atomic<bool>* stop = nullptr);

/// Records a live session as a trace file, so that it can be taught again
/// from the file with the same result. Lines go to `PATH.partial`, flushed
/// one by one (a killed session leaves them there); finish() renames the file
/// to PATH. The token is not recorded. A PATH.partial that exists (a killed
/// session's) is never replaced: the recorder refuses to start.
class TraceRecorder {
 public:
  /// Creates PATH.partial and writes the header. Throws InputError when it
  /// cannot be created, when it exists or when PATH may not be written
  /// (core/file_rules.hpp).
  TraceRecorder(const std::string& path, const TraceHeader& header);
  /// Appends one sample: its line as received, or (when `line` is empty)
  /// as TraceWriter writes it. Samples come in increasing time.
  void record(const LiveSample& sample);
  /// Closes the file and renames it over PATH (core's rename_into_place: a
  /// symlink there is replaced, a replaced file keeps its permissions).
  /// Throws InputError on failure.
  void finish();
  /// Samples recorded.
  std::uint64_t samples() const { return samples_; }

 private:
  std::string path_, partial_;
  std::unique_ptr<NewFileStream> out_;
  TraceWriter writer_;
  std::uint64_t samples_ = 0;
  bool finished_ = false;
};

}  // namespace vdt::hand
