#include "vdt/movemaster/import.hpp"

#include <algorithm>

#include "vdt/core/error.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/core/units.hpp"
#include "vdt/movemaster/drive_unit.hpp"

namespace vdt {

namespace {

/// Records the unit's motions as a program, on the arm with the program's
/// tool length.
class Recorder : public ArmDriver {
 public:
  Recorder(const ImportOptions& options) : options_(options) {
    model_ = load_robot_model(options.robot, options.tool_length);
    set_program_robot(program_, model_);
    program_.scene = options.scene;
    program_.source = options.source;
  }

  const RobotModel& model() const { return model_; }

  std::string move(const UnitMove& m) override {
    // The nest's path is not part of the program.
    if (m.command == "NT")
      return "";
    if (!program_.waypoints.empty())
      t_ += m.duration;
    Waypoint w;
    w.t = t_;
    w.q = m.to;
    w.pose = tool_pose5(model_, m.to);
    w.opening = closed_ ? 0.0 : model_.max_opening;
    w.motion = m.motion;
    program_.waypoints.push_back(w);
    return "";
  }

  void grip(bool close, double duration, bool first) override {
    closed_ = close;
    if (program_.waypoints.empty() || first)
      return;
    GripperEvent e;
    e.t = t_;
    e.waypoint = static_cast<int>(program_.waypoints.size()) - 1;
    e.action = close ? GripperAction::Close : GripperAction::Open;
    if (close)
      e.grip = grip_;
    program_.events.push_back(e);
    t_ += duration;
  }

  void grip_force(const GripForce& force) override { grip_ = force; }

  void dwell(double seconds) override { t_ += seconds; }

  void tool_length(double length) override {
    // Before the first motion a positive TL is the program's tool; later the
    // unit only computes with it (the hand on the arm stays the same).
    if (!program_.waypoints.empty() || !(length > 0) ||
        std::abs(length - program_.tool_length) < 1e-12)
      return;
    model_ = load_robot_model(options_.robot, length);
    program_.tool_length = model_.dims.tool_length;
  }

  void note(int file_line, const std::string& text) override {
    if (options_.log)
      options_.log->push_back("line " + std::to_string(file_line) + ": " + text);
  }

  Program finish() { return std::move(program_); }

 private:
  ImportOptions options_;
  RobotModel model_;
  Program program_;
  bool closed_ = false;
  GripForce grip_;  ///< what the last GP set (power-on: GP 10, 6, 3)
  double t_ = 0;    ///< clock [s]
};

}  // namespace

Program import_movemaster(const std::string& text, const std::string& file_name,
                          const ImportOptions& options) {
  const std::vector<UnitCommand> commands = parse_movemaster(text, file_name);
  if (commands.empty())
    throw InputError({file_name}, "no command in the file");
  Recorder recorder(options);
  DriveUnitOptions unit_options;
  unit_options.max_steps = options.max_steps;
  unit_options.inputs = options.inputs;
  DriveUnit unit(recorder.model(), recorder, unit_options);
  const auto run = [&](const UnitCommand& c) {
    const UnitReply r = unit.execute(c);
    if (r.error)
      throw InputError({file_name, r.error_line}, r.message);
  };
  for (const UnitCommand& c : commands)
    run(c);
  // Stored lines without an RN run once, as when START is pressed.
  if (unit.has_stored_program() && !unit.has_run()) {
    const std::optional<UnitCommand> rn =
        parse_unit_line("RN", file_name, commands.back().file_line);
    run(*rn);
  }
  return recorder.finish();
}

Program import_movemaster_file(const std::string& path, const ImportOptions& options) {
  return import_movemaster(read_text_file(path), path, options);
}

}  // namespace vdt
