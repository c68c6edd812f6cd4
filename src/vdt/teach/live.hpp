#pragma once
/// Live teaching: samples from a device (hand::SampleSource) go through the
/// same TeachSession::step as a trace file's, one by one in device time, so a
/// live session and the trace it recorded teach the same program. The loop
/// ends on a stop request (SIGINT, SIGTERM, a window closed), after a wall
/// time, when no sample came for an idle timeout, or when the source ends.
/// A source with a page (the browser) also sends commands: "save" ends the
/// session, "verify" is answered with the session's problems, "stop" and
/// "record" pause and resume teaching, "undo" takes back the last taught step
/// (when the teacher keeps a history: LiveTeacher::undo), and the idle
/// timeout counts from the page's last message of any kind.

#include <atomic>
#include <functional>
#include <string>

#include "vdt/hand/sample_source.hpp"
#include "vdt/teach/session.hpp"

namespace vdt {

/// When a live session ends. Times are wall-clock seconds; 0 means no limit.
struct LiveTeachOptions {
  double duration = 0;      ///< end this long after the start [s]
  double idle_timeout = 0;  ///< end when no sample (nor, from a page, any message) came for this
                            ///< long (from the start while none has) [s]
  double poll_period =
      0.05;  ///< longest wait before the stop flag and the limits are looked at again [s]
  /// Besides the stop flag, asked as often: true ends the session as a stop
  /// does (the journal could not be written). May be empty.
  std::function<bool()> should_end;
};

/// Why a live session ended.
enum class LiveEnd { Stopped, Duration, IdleTimeout, SourceFinished, Saved };

/// Name of an end reason: "stopped", "duration", "idle_timeout",
/// "source_finished", "saved" (the page's save command).
const char* live_end_name(LiveEnd end);

/// How a live session went.
struct LiveTeachResult {
  LiveEnd end = LiveEnd::Stopped;
  hand::SourceCounts counts;  ///< the source's counts at the end
  double wall_time = 0;       ///< how long it ran [s]
};

/// What a page's "undo" did: whether a step was taken back, and in words
/// what (or why nothing was).
struct LiveUndo {
  bool ok = false;
  std::string message;
};

/// What a live session teaches: a session fed one sample at a time that may
/// take back its last taught step. The session it shows may be another
/// object after an undo (a history replayed into a fresh session), so it is
/// asked for again after each call.
class LiveTeacher {
 public:
  virtual ~LiveTeacher() = default;
  /// Teaches one sample.
  virtual void step(const hand::HandSample& sample) = 0;
  /// The session as it stands now.
  virtual const TeachSession& session() const = 0;
  /// Takes back the last taught step (workflow::TeachWorkspace::undo does it
  /// for `vdt teach --live`); a bare session cannot.
  virtual LiveUndo undo() = 0;
};

/// Called after each step with the sample used and the wall time the step
/// finished (for recording and latency figures).
using LiveStepCallback =
    std::function<void(const hand::LiveSample& sample, hand::LiveClock::time_point stepped)>;

/// Called to show the session on the source's page: once at the start, after
/// each step and after each command; `recording` is false while stopped.
using LiveShowCallback = std::function<void(const TeachSession& session, bool recording)>;

/// The answer to a page's command other than verify: {"type": "answer",
/// "command", "ok", "message"} (docs/hand.md).
std::string page_command_answer(hand::PageCommand command, bool ok, const std::string& message);

/// The answer to the page's "verify": {"type": "verify", "t", "problems":
/// [...] in `vdt verify`'s schema} for the session's problems now.
std::string verify_answer(const TeachSession& session);

/// Steps `session` with every sample of `source` until `stop` is set or a
/// limit of `options` is reached. On `stop`, samples that have already
/// arrived (queued in the source) are still used, for at most 0.25 s. The session is never stepped
/// without a sample, so when the stream stops the hand and the robot stay where they are.
/// The page's commands (source.page()) are taken between samples; while
/// stopped, samples are received but not taught (nor passed to `after_step`).
/// Exceptions of the source or the session pass through.
LiveTeachResult run_live_teaching(LiveTeacher& teacher, hand::SampleSource& source,
                                  const LiveTeachOptions& options, const std::atomic<bool>& stop,
                                  const LiveStepCallback& after_step = {},
                                  const LiveShowCallback& show = {});
/// The same with a bare session, which keeps no history: the page's "undo"
/// is refused with its reason.
LiveTeachResult run_live_teaching(TeachSession& session, hand::SampleSource& source,
                                  const LiveTeachOptions& options, const std::atomic<bool>& stop,
                                  const LiveStepCallback& after_step = {},
                                  const LiveShowCallback& show = {});

/// The operator's palm resting on the robot's hand, 30 mm out from the flange
/// along the tool axis, so that a grasp binds at once: where a device that
/// moves the palm by rates (the SpaceMouse) starts it.
Isometry3d palm_on_robot_hand(const TeachSession& session);
/// The same for a robot whose tool centre point is at X_WT (a waypoint's).
Isometry3d palm_on_robot_hand(const RobotModel& robot, const Isometry3d& X_WT);

}  // namespace vdt
