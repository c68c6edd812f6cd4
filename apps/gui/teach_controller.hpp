#pragma once
/// What the GUI's panels command, on top of the libraries: the teaching
/// workspace (workflow::TeachWorkspace: the session, its history, the edits
/// and one undo/redo history), live trace recording, trace playback, and the
/// program operations (refine, verify, export, open and save, sessions). No
/// teaching or editing logic lives here: the workspace, refine_program,
/// verify_program and export_program do the work. Lengths [m], time [s].

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vdt/hand/sample_source.hpp"
#include "vdt/hand/trace.hpp"
#include "vdt/movemaster/export.hpp"
#include "vdt/physics/physics.hpp"
#include "vdt/program/refine.hpp"
#include "vdt/teach/live.hpp"
#include "vdt/teach/session.hpp"
#include "vdt/verify/verify.hpp"
#include "vdt/workflow/verify_task.hpp"
#include "vdt/workflow/workspace.hpp"

namespace vdt::gui {

// Where the window starts the palm: vdt::palm_on_robot_hand (teach/live.hpp).

/// A teaching session and the program operations around it.
class TeachController {
 public:
  /// Loads the scene file and its robot; the session filters the palm (One
  /// Euro) unless `options.filter` is turned off by the caller. Throws
  /// InputError for a bad scene.
  explicit TeachController(const std::string& scene_path, TeachOptions options = default_options());
  /// The GUI's session options: the One Euro filter on.
  static TeachOptions default_options();

  /// Feeds one sample to the session, keeps it in the history and writes it
  /// to the live trace when one is open.
  void step(const hand::HandSample& sample);
  /// The same for a live sample: the trace gets `line` (the sample's trace
  /// line as received) verbatim, so the recording teaches again bit for bit.
  void step(const hand::HandSample& sample, const std::string& line);

  const TeachSession& session() const { return workspace_->session(); }
  const Scene& scene() const { return workspace_->scene(); }
  const std::string& scene_path() const { return scene_path_; }
  const RobotModel& robot() const { return workspace_->robot(); }
  /// Samples fed to the present session, from its start.
  const std::vector<hand::HandSample>& history() const { return workspace_->history(); }
  /// The workspace: its edits and undo history (workflow/workspace.hpp).
  workflow::TeachWorkspace& workspace() { return *workspace_; }
  const workflow::TeachWorkspace& workspace() const { return *workspace_; }

  /// Recording: while recording, program() is the session's (it records while
  /// bound); stop() freezes a copy, record() goes back to the live one.
  bool recording() const { return workspace_->recording(); }
  void record() { workspace_->record(); }
  void stop() { workspace_->stop(); }
  /// The program the panels show and the operations use.
  const Program& program() const { return workspace_->program(); }

  /// Takes back the last step (an edit, or a taught segment) / does it again.
  /// Returns the step, or null when there is none. After a taught segment is
  /// undone or redone, last_sample() is where the palm was then.
  const workflow::EditStep* undo() { return workspace_->undo(); }
  const workflow::EditStep* redo() { return workspace_->redo(); }
  /// The last sample fed (an empty one before any).
  hand::HandSample last_sample() const {
    return history().empty() ? hand::HandSample{} : history().back();
  }

  /// Saves the session (scene, samples, program, undo history) to `path`.
  void save_session(const std::string& path) const;
  /// Opens a saved session: its scene, history, program (frozen) and undo
  /// history; trace playback and recording stop. Throws InputError.
  void open_session(const std::string& path);

  /// Writes every later sample to a trace file (vdt-hand-trace) as `vdt
  /// teach --save-trace` does (hand::TraceRecorder): it grows as
  /// PATH.partial, flushed per line, and stop_trace() renames it over PATH.
  /// Throws InputError when PATH may not be written (core/file_rules.hpp: a
  /// directory, FIFO or device) or a PATH.partial is there (a killed
  /// session's, kept). A symlink at PATH is replaced, never written through.
  /// `source` goes into the header (what produced the samples).
  void start_trace(const std::string& path,
                   const std::string& source = "vdt gui (mouse and keyboard)");
  /// Closes the trace and renames it into place; throws InputError when that
  /// fails (the samples then stay in PATH.partial). Nothing when not tracing.
  void stop_trace();
  bool tracing() const { return recorder_ != nullptr; }
  const std::string& trace_path() const { return trace_path_; }

  /// Starts a fresh session and queues the samples of a trace file to be fed
  /// by advance_trace (throws InputError for a bad trace).
  void play_trace(const std::string& path);
  /// Feeds the queued samples with t <= `t` [s] of the trace's clock (to
  /// `divert` instead of the session when given: a waypoint moved by hand);
  /// returns the last sample fed, if any.
  std::optional<hand::HandSample> advance_trace(
      double t, const std::function<void(const hand::HandSample&)>& divert = {});
  bool playing_trace() const { return trace_next_ < trace_.size(); }
  /// Time of the first queued sample [s] (to start the trace's clock).
  double trace_start_time() const { return trace_.empty() ? 0.0 : trace_.front().t; }

  /// Refines program() with the replay shortcut check of verification and
  /// freezes the result.
  RefineResult refine(const RefineOptions& options);
  /// Verifies program() by replay in its scene and, given `physics_unit_speed`,
  /// simulates it with weight and friction with the arm at that SP level
  /// (workflow::verify_task, as `vdt verify [--physics]` does).
  workflow::TaskVerdict verify(std::optional<int> physics_unit_speed = std::nullopt) const;
  /// Exports program() to `path` (and PATH.meta.json for MOVEMASTER). Returns
  /// the result; nothing is written when it failed.
  ExportResult export_to(const std::string& path, ExportFormat format) const;
  /// Saves program() (vdt-program).
  void save_program(const std::string& path) const;
  /// Loads a program and freezes it as program().
  void load_program(const std::string& path);
  /// The scene program() was taught in: its embedded scene, or the session's.
  Scene program_scene() const;
  /// The robot program() names: the session's, or (for a loaded program with
  /// another tool) the description it names.
  RobotModel program_robot() const;
  /// Starts over in another scene (history, trace playback and program dropped).
  void open_scene(const std::string& path);
  /// Writes the session's scene file as read (its start, not the moved objects).
  void save_scene(const std::string& path) const;

 private:
  void feed(const hand::HandSample& sample);
  void restart();

  std::string scene_path_;
  TeachOptions options_;
  std::unique_ptr<workflow::TeachWorkspace> workspace_;
  std::unique_ptr<hand::TraceRecorder> recorder_;  // the live trace, while tracing
  std::string trace_path_;
  std::vector<hand::HandSample> trace_;  // queued for playback
  size_t trace_next_ = 0;
};

}  // namespace vdt::gui
