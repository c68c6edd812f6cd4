#pragma once
/// A teaching workspace: a teaching session fed with the operator's samples
/// (kept, so a taught segment can be undone by replaying the history up to
/// it), the program as it stands (the session's while recording, a frozen
/// copy after Stop), the edits of that program, and one undo/redo history
/// over both. The window is a client of this class; so are tests, without a
/// window. Lengths [m], angles [rad], time [s].

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vdt/movemaster/export.hpp"
#include "vdt/teach/session.hpp"
#include "vdt/workflow/edit.hpp"

namespace vdt::workflow {

/// A teaching session, its history and the edits of its program.
class TeachWorkspace {
 public:
  /// Teaches in `scene` with `robot` (copies).
  TeachWorkspace(Scene scene, RobotModel robot, TeachOptions options);

  /// Feeds one sample to the session and keeps it. While recording, a taught
  /// segment begins where the robot's hand becomes bound and where a gripper
  /// event is recorded; it ends at the next such point, when the hand is let
  /// go, at stop() and before any edit, undo or redo. Each segment that
  /// recorded something is one undo step.
  void step(const hand::HandSample& sample);

  const TeachSession& session() const { return *session_; }
  const Scene& scene() const { return scene_; }
  const RobotModel& robot() const { return robot_; }
  const TeachOptions& options() const { return options_; }
  /// Sets the force GP sets for the closes taught from now on (and on the
  /// closes of a session restarted on the history, which takes the options).
  void set_grip_force(const GripForce& grip);
  /// Samples fed to the present session, from its start.
  const std::vector<hand::HandSample>& history() const { return history_; }

  /// Recording: program() grows with what the session records; stop()
  /// freezes a copy (ending the open segment); record() goes on recording:
  /// the program as it stands (stopped, edited, refined or opened) followed
  /// by what the session recorded since it was frozen.
  bool recording() const { return !frozen_; }
  void record();
  void stop();
  /// The program as it stands: frozen after stop(); while recording, the
  /// session's program, or after an edit (or record() on a frozen program)
  /// that program followed by what the session recorded since.
  const Program& program() const {
    return frozen_ ? *frozen_ : base_ ? composed_ : session_->program();
  }
  /// Replaces the program by `program`, frozen (an opened or refined one);
  /// not an undo step.
  void freeze(Program program);

  /// The edits (edit.hpp) of program(), frozen or being recorded (recording
  /// goes on: later waypoints append to the edited program). Each done edit
  /// is one undo step.
  EditResult delete_waypoint(int index);
  EditResult set_waypoint_pose(int index, const Pose5& pose);
  /// Inserts the robot's present joints and opening after waypoint `after`.
  EditResult insert_waypoint(int after);
  EditResult move_event(int event, int waypoint);
  EditResult set_motion(int index, Motion motion);

  /// Takes back the last step: an edit restores the program before it; a
  /// taught segment restarts the session on the history before it (the
  /// objects it moved go back, recording resumes). Returns the step, or null
  /// when there is none.
  const EditStep* undo();
  /// Does the last undone step again (a segment's samples are fed again).
  const EditStep* redo();
  const EditHistory& edits() const { return edits_; }

  /// Restores a saved state: the history fed to a fresh session, the
  /// program (frozen when given) and the undo history.
  void restore(std::vector<hand::HandSample> history, std::optional<Program> frozen,
               std::vector<EditStep> undo, std::vector<EditStep> redo);
  /// The frozen program, if any.
  const std::optional<Program>& frozen() const { return frozen_; }
  /// Starts over: a fresh session, no history, no program, no steps.
  void reset();
  /// Hands the session over when teaching has ended (a live run's result);
  /// the workspace may then only be reset() or destroyed.
  std::unique_ptr<TeachSession> release_session() { return std::move(session_); }

 private:
  void feed(const hand::HandSample& sample);
  void open_segment(size_t start);
  void close_segment(size_t end);
  void refeed(size_t keep);
  EditResult apply(EditKind kind, std::string description, int waypoint, const EditResult& result,
                   Program edited);
  /// The program to edit (the open segment ended first).
  const Program& editable();
  /// How far the session's program had come: its sizes and time.
  struct Marks {
    size_t waypoints = 0, events = 0;
    double t = 0;  ///< [s]
  };
  Marks marks_now() const;
  /// While recording: `program` stands for the session's program as it was
  /// at `marks`; what the session recorded after is appended to it.
  void rebase(Program program, const Marks& marks);
  /// program() while recording on a base: the base, then the session's
  /// waypoints and events after the marks (appended since the last call).
  void compose();
  /// Sets the program after an edit, undo or redo of an edit.
  void set_program(Program program);
  /// While recording: ends the open segment and, while bound, opens the next.
  void split_segment();

  Scene scene_;
  RobotModel robot_;
  TeachOptions options_;
  std::unique_ptr<TeachSession> session_;
  std::vector<hand::HandSample> history_;
  std::optional<Program> frozen_;
  EditHistory edits_;
  EditChecker checker_;
  std::optional<size_t> segment_start_;  // history index of the open segment's first sample
  size_t segment_size_ = 0;              // waypoints + events when it opened
  bool replaying_ = false;               // re-feeding: no segments are recorded
  // Recording on a base (after an edit while recording, or record() after
  // stop()): the program is base_ followed by the session's waypoints from
  // base_waypoint_ and events from base_event_ on, kept in composed_ (which
  // holds the session's up to composed_waypoint_ / composed_event_).
  std::optional<Program> base_;
  size_t base_waypoint_ = 0, base_event_ = 0;
  double base_time_shift_ = 0;  // added to the session's later times [s]
  Marks frozen_marks_;          // the session's when the program was frozen
  bool composed_stale_ = true;
  Program composed_;
  size_t composed_waypoint_ = 0, composed_event_ = 0;
};

/// The edits in effect since teaching (the undo history's steps that are
/// not taught segments, oldest first), as the MOVEMASTER metadata lists them.
std::vector<ExportEdit> edits_since_teaching(const EditHistory& history);

}  // namespace vdt::workflow
