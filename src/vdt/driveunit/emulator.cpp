#include "vdt/driveunit/emulator.hpp"

#include "vdt/core/error.hpp"

namespace vdt {

/// Every answer ends in CR LF, which both public client libraries
/// (Springwald/Movemaster-RV-M1-Library, max-hans/movemaster-lib) wait for.
constexpr const char* kAnswerEnd = "\r\n";

Emulator::Emulator(const RobotModel& robot, const Scene& scene, const EmulatorOptions& options) {
  arm_ = std::make_unique<SceneArm>(robot, scene, SceneArmOptions{}, options.on_step);
  DriveUnitOptions unit_options;
  unit_options.max_steps = options.max_steps;
  unit_options.inputs = options.inputs;
  unit_options.start = scene.initial_joints;
  unit_ = std::make_unique<DriveUnit>(robot, *arm_, unit_options);
}

std::optional<std::string> Emulator::handle_line(const std::string& line,
                                                 nlohmann::ordered_json* log) {
  ++lines_;
  const long moves_before = arm_->moves();
  UnitReply reply;
  std::string command;
  try {
    const std::optional<UnitCommand> c = parse_unit_line(line, "serial", lines_);
    if (c) {
      command = c->label ? std::to_string(c->label) + " " + c->text : c->text;
      reply = unit_->execute(*c);
    }
  } catch (const InputError& e) {
    // An illegal command: the unit enters error mode.
    unit_->enter_error_mode();
    reply.error = true;
    reply.message = e.reason();
  }
  if (log) {
    *log = {{"line", lines_},
            {"received", line},
            {"command", command},
            {"time_s", arm_->time()},
            {"moves", arm_->moves() - moves_before},
            {"error", unit_->error_state()}};
    if (reply.answer)
      (*log)["answer"] = *reply.answer;
    if (reply.error)
      (*log)["message"] = reply.message;
  }
  if (!reply.answer)
    return std::nullopt;
  return *reply.answer + kAnswerEnd;
}

}  // namespace vdt
