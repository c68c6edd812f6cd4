#pragma once
/// The drive-unit emulator: lines received over the serial line run on the
/// drive unit's state machine (vdt::movemaster's DriveUnit) with the simulated
/// arm in a scene (SceneArm); reading commands are answered in the unit's
/// form, each answer ending in CR LF (docs/movemaster.md). Transport-free:
/// `vdt drive-unit` feeds it from a pseudo-terminal.

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "vdt/driveunit/line_splitter.hpp"
#include "vdt/driveunit/scene_arm.hpp"

namespace vdt {

/// The scene's objects where `cell` holds them, by name: "position" of the
/// bottom-face centre [mm] and "rpy" [deg], as `vdt verify`'s "objects".
nlohmann::ordered_json object_placements_json(const Cell& cell);

/// Options of the emulator.
struct EmulatorOptions {
  long max_steps = 100000;  ///< stored-program lines one RN may run
  std::vector<int> inputs;  ///< the input port's values (DriveUnitOptions::inputs)
  /// Called after each step of a motion with the joints and the simulated
  /// time [s] (pacing, display); may be empty.
  std::function<void(const Joints&, double)> on_step;
  /// The log's records also have "path": every configuration the command
  /// stepped through (path_entry_json), so a log shows the way the arm went.
  bool log_path = false;
};

/// One configuration of a motion, as the log's "path" lists it: "t" (the
/// simulated time [s]), "tcp" ("position" [mm], "pitch" and "roll" [deg], as
/// a program's waypoints) and, while the hand holds a part, "part" (its
/// "position" [mm] and "rpy" [deg], as object_placements_json).
nlohmann::ordered_json path_entry_json(const Cell& cell, double t);

/// One emulated drive unit.
class Emulator {
 public:
  Emulator(const RobotModel& robot, const Scene& scene, const EmulatorOptions& options = {});
  // Its arm calls back into it (the path): neither copied nor moved.
  Emulator(const Emulator&) = delete;
  Emulator& operator=(const Emulator&) = delete;

  /// Runs one received line (without its ending). Returns the answer to send
  /// (ending in CR LF), or nothing. A line the unit cannot parse puts it into
  /// error mode. `log` receives the command's record: line, command, answer,
  /// error, moves and the simulated time; with a scene that has objects also
  /// "held" (the part in the hand, or null) and "objects" (where each is);
  /// with EmulatorOptions::log_path also "path" when the command stepped.
  std::optional<std::string> handle_line(const std::string& line, nlohmann::ordered_json* log);

  /// Runs one line as the serial reader gives it. An empty line is ignored:
  /// no answer and no record (`log` is left as it is). A line longer than the
  /// reader keeps (SerialLine::dropped) or holding a byte outside 7-bit ASCII
  /// (the unit's 7 data bits cannot carry it) puts the unit into error mode
  /// without being parsed; the record's "received" shows such bytes escaped
  /// (\xNN, escape_for_message), so the log stays valid JSON.
  std::optional<std::string> handle_line(const SerialLine& line, nlohmann::ordered_json* log);

  /// Joints of the arm now [rad].
  const Joints& joints() const { return arm_->joints(); }
  /// The emulated arm and its cell (for display).
  const SceneArm& arm() const { return *arm_; }
  /// 0 or 2, as ER answers.
  int error_state() const { return unit_->error_state(); }

 private:
  // The record of the line just run (handle_line's `log`).
  void write_record(const std::string& received, const std::string& command, const UnitReply& reply,
                    long moves_before, nlohmann::ordered_json& log);

  std::unique_ptr<SceneArm> arm_;
  std::unique_ptr<DriveUnit> unit_;
  int lines_ = 0;
  bool log_path_ = false;
  nlohmann::ordered_json path_;  // the present command's path (log_path_)
};

}  // namespace vdt
