#include "vdt/teach/live.hpp"

#include <algorithm>
#include <chrono>

#include <nlohmann/json.hpp>

namespace vdt {

namespace {

// Where the palm rests on the robot's hand: this far out from the flange [m]
// (the GUI's starting palm, apps/gui teach_controller).
constexpr double kPalmOffsetFromFlange = 0.03;
// On a stop request, samples that have already arrived are still used, for
// at most this long [s] (a sender that has finished is then taught in full).
constexpr double kStopDrainTime = 0.25;

double seconds_since(hand::LiveClock::time_point t) {
  return std::chrono::duration<double>(hand::LiveClock::now() - t).count();
}

// The page's side of a live session: its commands and what it is shown.
class PageSide {
 public:
  PageSide(hand::SampleSource& source, LiveTeacher& teacher, const LiveShowCallback& show)
      : page_(source.page()), teacher_(teacher), show_(show) {}
  bool recording() const { return recording_; }
  void show() const {
    if (show_)
      show_(teacher_.session(), recording_);
  }
  // The latest of `t` and the page's last message of any kind.
  hand::LiveClock::time_point last_heard(hand::LiveClock::time_point t) const {
    const auto heard = page_ ? page_->last_message() : std::nullopt;
    return heard ? std::max(t, *heard) : t;
  }
  // Takes the waiting commands; true when one asked to save (end the session).
  bool take_commands() {
    if (page_ == nullptr)
      return false;
    while (const auto command = page_->next_command()) {
      if (*command == hand::PageCommand::Save) {
        page_->send(page_command_answer(*command, true, "saving the program; the session ends"));
        return true;
      }
      page_->send(answer(*command));
      show();
    }
    return false;
  }

 private:
  std::string answer(hand::PageCommand command) {
    switch (command) {
      case hand::PageCommand::Verify:
        return verify_answer(teacher_.session());
      case hand::PageCommand::Stop:
        recording_ = false;
        return page_command_answer(command, true, "stopped: the hand's motion is not taught");
      case hand::PageCommand::Record:
        recording_ = true;
        return page_command_answer(command, true, "recording");
      case hand::PageCommand::Undo: {
        const LiveUndo undone = teacher_.undo();
        return page_command_answer(command, undone.ok, undone.message);
      }
      case hand::PageCommand::Save:
        break;
    }
    return page_command_answer(command, false, "unknown command");
  }

  hand::PageLink* page_;
  LiveTeacher& teacher_;
  const LiveShowCallback& show_;
  bool recording_ = true;
};

// A bare session: it teaches, and keeps no history to undo with.
class SessionTeacher final : public LiveTeacher {
 public:
  explicit SessionTeacher(TeachSession& session) : session_(session) {}
  void step(const hand::HandSample& sample) override { session_.step(sample); }
  const TeachSession& session() const override { return session_; }
  LiveUndo undo() override {
    return {false,
            "undo is not available here: this session keeps no history (vdt teach "
            "--live and vdt gui have it)"};
  }

 private:
  TeachSession& session_;
};

}  // namespace

std::string page_command_answer(hand::PageCommand command, bool ok, const std::string& message) {
  return nlohmann::ordered_json{{"type", "answer"},
                                {"command", hand::page_command_name(command)},
                                {"ok", ok},
                                {"message", message}}
      .dump();
}

std::string verify_answer(const TeachSession& session) {
  nlohmann::ordered_json problems = nlohmann::ordered_json::array();
  for (const Problem& p : session.problems())
    problems.push_back(problem_to_json(p));
  return nlohmann::ordered_json{
      {"type", "verify"}, {"t", session.state().t}, {"problems", problems}}
      .dump();
}

const char* live_end_name(LiveEnd end) {
  switch (end) {
    case LiveEnd::Stopped:
      return "stopped";
    case LiveEnd::Duration:
      return "duration";
    case LiveEnd::IdleTimeout:
      return "idle_timeout";
    case LiveEnd::SourceFinished:
      return "source_finished";
    case LiveEnd::Saved:
      return "saved";
  }
  return "stopped";
}

LiveTeachResult run_live_teaching(TeachSession& session, hand::SampleSource& source,
                                  const LiveTeachOptions& options, const std::atomic<bool>& stop,
                                  const LiveStepCallback& after_step,
                                  const LiveShowCallback& show) {
  SessionTeacher teacher(session);
  return run_live_teaching(teacher, source, options, stop, after_step, show);
}

LiveTeachResult run_live_teaching(LiveTeacher& teacher, hand::SampleSource& source,
                                  const LiveTeachOptions& options, const std::atomic<bool>& stop,
                                  const LiveStepCallback& after_step,
                                  const LiveShowCallback& show) {
  const auto start = hand::LiveClock::now();
  auto last_sample = start;
  LiveTeachResult result;
  PageSide page(source, teacher, show);
  page.show();
  for (;;) {
    if (page.take_commands()) {
      result.end = LiveEnd::Saved;
      break;
    }
    // The limits, looked at between samples and at least every poll period.
    if (stop.load() || (options.should_end && options.should_end())) {
      result.end = LiveEnd::Stopped;
      const auto drain_start = hand::LiveClock::now();
      while (seconds_since(drain_start) < kStopDrainTime) {
        const auto sample = source.next(0);
        if (!sample)
          break;
        if (!page.recording())
          continue;
        teacher.step(sample->sample);
        if (after_step)
          after_step(*sample, hand::LiveClock::now());
      }
      page.show();
      break;
    }
    const double running = seconds_since(start);
    if (options.duration > 0 && running >= options.duration) {
      result.end = LiveEnd::Duration;
      break;
    }
    const double idle = seconds_since(page.last_heard(last_sample));
    if (options.idle_timeout > 0 && idle >= options.idle_timeout) {
      result.end = LiveEnd::IdleTimeout;
      break;
    }
    if (source.finished()) {
      result.end = LiveEnd::SourceFinished;
      break;
    }

    // Wait for a sample no longer than the nearest limit.
    double wait = options.poll_period;
    if (options.duration > 0)
      wait = std::min(wait, options.duration - running);
    if (options.idle_timeout > 0)
      wait = std::min(wait, options.idle_timeout - idle);
    const auto sample = source.next(std::max(0.0, wait));
    if (!sample)
      continue;
    last_sample = hand::LiveClock::now();
    if (!page.recording())
      continue;
    teacher.step(sample->sample);
    last_sample = hand::LiveClock::now();
    if (after_step)
      after_step(*sample, last_sample);
    page.show();
  }
  result.counts = source.counts();
  result.wall_time = seconds_since(start);
  return result;
}

Isometry3d palm_on_robot_hand(const TeachSession& session) {
  return palm_on_robot_hand(session.robot(), session.frames().X_WT);
}

Isometry3d palm_on_robot_hand(const RobotModel& robot, const Isometry3d& X_WT) {
  const Isometry3d X_WF = X_WT * X_TH(robot);
  return X_WF * make_pose(Vector3d(kPalmOffsetFromFlange, 0, 0));
}

}  // namespace vdt
