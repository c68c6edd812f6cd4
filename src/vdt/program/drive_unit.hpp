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

#include "vdt/program/movemaster.hpp"
#include "vdt/program/program.hpp"

namespace vdt {

/// Speeds of the unit at SP n, as fractions of the top speeds: (n + 1) / 10.
/// Source: tompa-lab/FORTRONIQ ar/rv-m1/rvm1_podaci.js (BRZINE), marked there
/// as an assumption: the manual gives 10 levels and at most 1000 mm/s, the
/// joints' top speeds 120, 72, 109, 100, 163 deg/s; no per-level table found.
double unit_speed_fraction(int speed);

/// Top path speed of the TCP at SP 9 [m/s] (same source).
inline constexpr double kUnitTopPathSpeed = 1.0;

/// Time [s] in which the unit's joints (and the TCP on a straight move)
/// reach their top speed at a level, from rest, and come to rest from it: no
/// figure is published (shared/reference/rv-m1.md gives the top speeds and
/// `SP n, H|L`'s two accelerations, not their values), so 0.2 s is assumed.
/// Each move runs from rest to rest (MO, MS and each MC point stop), so this
/// bounds a short move's acceleration at top speed / 0.2 s.
inline constexpr double kUnitRampTime = 0.2;

/// Time [s] to travel `distance` from rest to rest at `top_speed` reached in
/// kUnitRampTime (units of distance and speed alike): distance / top_speed
/// + kUnitRampTime when the top speed is reached, else the triangle
/// 2 sqrt(distance kUnitRampTime / top_speed).
double unit_ramped_time(double distance, double top_speed);

/// The fraction of a move of `duration` [s] done at `t` [s] from its start,
/// as the unit runs it (unit_ramped_time's profile): constant acceleration
/// for min(kUnitRampTime, duration / 2), constant speed, constant braking.
/// 0 before the start, 1 after the end.
double unit_move_fraction(double t, double duration);

/// Time [s] the unit takes for a joint-interpolated move between a and b at
/// SP `speed`: the slowest joint's unit_ramped_time.
/// `top_speed` [rad/s or m/s per joint]: any arm's (RobotModel::joint_speed);
/// null for the RV-M1's (bundled_rv_m1_model's).
double unit_joint_move_time(const Joints& a, const Joints& b, int speed,
                            const Joints* top_speed = nullptr);

/// Time [s] for a straight move: the longer of the joint time and the path
/// length's unit_ramped_time at the path speed.
double unit_straight_move_time(const Joints& a, const Joints& b, double path_m, int speed,
                               const Joints* top_speed = nullptr);

/// Time GO takes on the unit [s]: the bundled RV-M1 description's go_time
/// (data/robots/rv-m1.json: 0.4 s, FORTRONIQ's assumption).
double unit_open_time();
/// Time GC takes until GP sets another [s] (FORTRONIQ's GP 10, 6, 3 at power-on: 0.3 s).
inline constexpr double kUnitCloseTime = 0.3;

/// Time [s] the unit takes for the move from waypoint `from` to waypoint `to`
/// at SP `speed`, by `to`'s motion (unit_joint_move_time, or
/// unit_straight_move_time along the TCP's path): the one clock of the
/// program's moves that unit_program_duration, the window's timeline and the
/// physical run count.
double unit_segment_time(const Waypoint& from, const Waypoint& to, int speed,
                         const Joints* top_speed = nullptr);

/// The top speeds a program's moves are timed at: its arm's
/// (Program::joint_speed), or null for the RV-M1's.
const Joints* program_top_speed(const Program& program);

/// The TI [s] that `vdt export` writes after each GC and GO by default, and
/// so the dwell unit_program_duration and the physical run count: 0.5 s.
inline constexpr double kUnitGripDwell = 0.5;

/// Time [s] a gripper event takes on the unit (closing: its GP's starting
/// time, 0.3 s at GP 10, 6, 3; opening 0.4 s) with the `grip_dwell` [s] (the
/// TI) after it.
double unit_event_time(const GripperEvent& event, double grip_dwell);

/// Time [s] the drive unit takes to run `program` as `vdt export` writes it
/// at SP `speed`: each move between waypoints at the unit's speeds (joint
/// interpolation, or straight for MS), and for each gripper event its time
/// (closing: its GP's starting time, 0.3 s at GP 10, 6, 3; opening 0.4 s) plus
/// `grip_dwell` [s] (the TI after it).
double unit_program_duration(const Program& program, int speed,
                             double grip_dwell = kUnitGripDwell);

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
