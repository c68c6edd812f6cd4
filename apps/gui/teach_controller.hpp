#pragma once
/// What the GUI's panels command, on top of the libraries: a teaching session
/// fed with the operator's samples (kept, so the last recorded segment can be
/// undone by replaying the history up to it), live trace recording, trace
/// playback, and the program operations (refine, verify, export, open and
/// save). No teaching logic lives here: TeachSession, refine_program,
/// verify_program and export_program do the work. Lengths [m], time [s].

#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vdt/hand/trace.hpp"
#include "vdt/program/export.hpp"
#include "vdt/program/refine.hpp"
#include "vdt/teach/live.hpp"
#include "vdt/teach/session.hpp"
#include "vdt/verify/verify.hpp"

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

  const TeachSession& session() const { return *session_; }
  const Scene& scene() const { return scene_; }
  const std::string& scene_path() const { return scene_path_; }
  const RobotModel& robot() const { return robot_; }
  /// Samples fed to the present session, from its start.
  const std::vector<hand::HandSample>& history() const { return history_; }

  /// Recording: while recording, program() is the session's (it records while
  /// bound); stop() freezes a copy, record() goes back to the live one.
  bool recording() const { return !frozen_; }
  void record() { frozen_.reset(); }
  void stop() { frozen_ = session_->program(); }
  /// The program the panels show and the operations use.
  const Program& program() const { return frozen_ ? *frozen_ : session_->program(); }

  /// Recorded segments (bindings) that undo_last_segment can take back.
  int segments() const { return static_cast<int>(binding_starts_.size()); }
  /// Starts a fresh session and re-feeds the history up to the sample where
  /// the last binding began, dropping the rest; recording resumes. Returns the
  /// last re-fed sample (the palm's pose then), or nothing when there is no
  /// segment to undo.
  std::optional<hand::HandSample> undo_last_segment();

  /// Writes every later sample to a trace file (vdt-hand-trace, flushed per
  /// line). Throws InputError when the file cannot be opened.
  /// `source` goes into the header (what produced the samples).
  void start_trace(const std::string& path,
                   const std::string& source = "vdt gui (mouse and keyboard)");
  void stop_trace();
  bool tracing() const { return trace_writer_ != nullptr; }
  const std::string& trace_path() const { return trace_path_; }

  /// Starts a fresh session and queues the samples of a trace file to be fed
  /// by advance_trace (throws InputError for a bad trace).
  void play_trace(const std::string& path);
  /// Feeds the queued samples with t <= `t` [s] of the trace's clock; returns
  /// the last sample fed, if any.
  std::optional<hand::HandSample> advance_trace(double t);
  bool playing_trace() const { return trace_next_ < trace_.size(); }
  /// Time of the first queued sample [s] (to start the trace's clock).
  double trace_start_time() const { return trace_.empty() ? 0.0 : trace_.front().t; }

  /// Refines program() with the replay shortcut check of verification and
  /// freezes the result.
  RefineResult refine(const RefineOptions& options);
  /// Verifies program() by replay in its scene.
  VerifyReport verify() const;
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
  void restart();
  void feed(const hand::HandSample& sample);

  std::string scene_path_;
  Scene scene_;
  RobotModel robot_;
  TeachOptions options_;
  std::unique_ptr<TeachSession> session_;
  std::vector<hand::HandSample> history_;
  std::vector<size_t> binding_starts_;  // history index of each binding's first sample
  std::optional<Program> frozen_;
  std::unique_ptr<std::ofstream> trace_file_;
  std::unique_ptr<hand::TraceWriter> trace_writer_;
  std::string trace_path_;
  std::vector<hand::HandSample> trace_;  // queued for playback
  size_t trace_next_ = 0;
};

}  // namespace vdt::gui
