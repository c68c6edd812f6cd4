#pragma once
/// The RV-M1 drive unit as a state machine (docs/movemaster.md): the
/// 629-position table, the stored program with its counters, register,
/// loops and subroutines, the I/O ports, the speed, the tool length the unit
/// computes with, the hand and the error state. It runs parsed commands
/// (movemaster.hpp) and hands every motion to an ArmDriver, which is where
/// the importer (it records waypoints) and the emulator (it moves the
/// simulated arm in a scene) differ.

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vdt/movemaster/movemaster.hpp"
#include "vdt/program/program.hpp"
#include "vdt/program/timing.hpp"

namespace vdt {

/// One motion the unit commands.
struct UnitMove {
  Joints from{};            ///< joints at the start [rad]
  Joints to{};              ///< joints at the end [rad]
  std::vector<Joints> via;  ///< straight moves: the intermediate points the unit computed
  Motion motion = Motion::Joint;
  double duration = 0;  ///< at the unit's speed [s]
  int file_line = 0;    ///< the command's line in its file
  std::string command;  ///< the command that moves, e.g. "MO" ("NT": the nest)
};

/// Where the unit's motions and signals go.
class ArmDriver {
 public:
  virtual ~ArmDriver() = default;
  /// Carries out a move; returns an empty string, or why the arm could not
  /// (e.g. a collision), which puts the unit into error mode.
  virtual std::string move(const UnitMove& move) = 0;
  /// The hand closes (GC) or opens (GO), taking `duration` [s]. `first` is
  /// set when an O / C flag of a motion gives the hand's state for the first
  /// time, so a recorder can take it as the starting state rather than an event.
  virtual void grip(bool close, double duration, bool first) = 0;
  /// GP set the hand's force for the closes that follow.
  virtual void grip_force(const GripForce& force) { (void)force; }
  /// The unit waits `seconds` (TI).
  virtual void dwell(double seconds) = 0;
  /// TL changed the tool length the unit computes with [m].
  virtual void tool_length(double length) { (void)length; }
  /// A note for the log: output port changes, warnings.
  virtual void note(int file_line, const std::string& text) = 0;
};

/// Options of the unit.
struct DriveUnitOptions {
  long max_steps = 100000;  ///< stored-program lines one RN may run before it is stopped
  std::vector<int> inputs;  ///< successive values of the input port: it shows one until ID / IN
                            ///< reads it, then the next; the last stays
  Joints start{};           ///< joints at power-on [rad]
  /// Tool length the unit computes with until the first TL [m]; negative:
  /// the model's (the importer's program tool). See kUnitPowerOnToolLength.
  double power_on_tool_length = -1;
};

/// The unit's own tool length at power-on [m]: 107 mm for the standard hand
/// (tompa-lab/FORTRONIQ rvm1_jezik_podaci.js, TL: "approximately 107 mm with
/// the motor hand", its reading of the manual; docs/movemaster.md).
inline constexpr double kUnitPowerOnToolLength = 0.107;

/// What a command did.
struct UnitReply {
  std::optional<std::string>
      answer;               ///< the line the unit sends back (WH, PR, ER, ...), without CR LF
  bool error = false;       ///< the command put the unit into error mode
  std::string message;      ///< why, naming the command
  int error_line = 0;       ///< file line of the failing command (a stored line's own line)
  bool step_limit = false;  ///< RN stopped at max_steps
};

/// The drive unit. `model` is the robot whose kinematics the unit computes
/// with; TL changes only the unit's own copy of its tool length.
class DriveUnit {
 public:
  DriveUnit(const RobotModel& model, ArmDriver& arm, const DriveUnitOptions& options = {});

  /// Runs one command. A numbered line is stored, not run. In error mode only
  /// RS and the reading commands are run; anything else is ignored.
  UnitReply execute(const UnitCommand& command);

  /// Enters error mode, as the unit does on a line it cannot parse.
  void enter_error_mode() { error_ = true; }
  /// 0 no error, 2 error mode (ER's answer).
  int error_state() const { return error_ ? 2 : 0; }
  /// Current joints [rad].
  const Joints& joints() const { return q_; }
  /// Whether the hand is closed (unknown until GC, GO or a flag: open).
  bool hand_closed() const { return hand_closed_.value_or(false); }
  /// Whether any line is stored.
  bool has_stored_program() const { return !stored_.empty(); }
  /// Whether RN has been run.
  bool has_run() const { return has_run_; }
  /// The speed level SP 0..9.
  int speed() const { return speed_; }
  /// The hand's force GP set (power-on: GP 10, 6, 3).
  const GripForce& grip_force() const { return grip_; }

  /// A position in the unit's form: x, y, z [mm], pitch, roll [deg].
  using UnitPose = std::array<double, 5>;

 private:
  struct Position {
    UnitPose pose{};
    int grip_flag = 0;  ///< GF at definition
  };
  struct Loop {
    int rc_label;  ///< line of the RC
    long left;     ///< repetitions still to run after this one
  };

  // Direct execution of one command (in or out of a stored program).
  UnitReply run(const UnitCommand& c);
  UnitReply run_motion(const UnitCommand& c);
  UnitReply run_continuous(const UnitCommand& c);
  UnitReply run_position(const UnitCommand& c);
  UnitReply run_hand_and_setup(const UnitCommand& c);
  UnitReply run_io(const UnitCommand& c);
  UnitReply run_read(const UnitCommand& c);
  UnitReply run_program(int from, int to);
  // One step of a running program: the label of the next line to run, or -1 to end.
  int step(std::map<int, UnitCommand>::const_iterator it, UnitReply& reply);
  int step_control(const UnitCommand& c, int next, UnitReply& reply);

  UnitReply fail(const UnitCommand& c, const std::string& what);
  const Position* defined(int n) const;
  UnitPose current_pose() const;
  // The move from `from` to pose v (with `points` intermediate points when
  // straight), each checked reachable; nothing and `why` when one is not.
  std::optional<UnitMove> plan_pose_move(const UnitCommand& c, const Joints& from,
                                         const UnitPose& v, Motion motion, int points,
                                         std::string& why) const;
  // Hands a planned move to the arm.
  UnitReply carry_out(const UnitCommand& c, const UnitMove& m);
  UnitReply move_to_pose(const UnitCommand& c, const UnitPose& v, Motion motion, int points);
  UnitReply move_to_joints(const UnitCommand& c, const Joints& q);
  UnitReply apply_hand_flag(const UnitCommand& c);
  std::string check_roll(const UnitPose& v) const;
  int jump_target(int label, const UnitCommand& c, UnitReply& reply) const;
  int input_value() const;

  RobotModel model_;  ///< with the unit's tool length (TL)
  ArmDriver& arm_;
  DriveUnitOptions options_;
  Joints q_{};
  Joints origin_{};  ///< the user origin (HO; all zero until set)
  int speed_ = 4;    ///< SP after power-on: 4 (FORTRONIQ's assumption, the pendant's MOV speed)
  std::optional<bool> hand_closed_;
  int grip_flag_ = 0;
  GripForce grip_;  ///< what GP set (power-on: GP 10, 6, 3); GC takes its starting time
  bool error_ = false;
  bool has_run_ = false;
  int last_position_ = 0;  ///< the last position moved to (IP / DP)
  std::vector<std::optional<Position>> positions_;
  std::map<int, UnitCommand> stored_;
  std::map<int, UnitCommand> eprom_stored_;
  std::vector<std::optional<Position>> eprom_positions_;
  std::array<long, 100> counters_{};
  long register_ = 0;
  size_t next_input_ = 0;
  long last_input_ = 0;
  long outputs_ = 0;
  std::vector<int> subroutines_;  ///< return labels (-1: past the end)
  std::vector<Loop> loops_;
  std::optional<std::pair<int, int>> interrupt_;  ///< EA: (signed bit + 1, line)
  std::array<int, 3> pallet_{};
};

}  // namespace vdt
