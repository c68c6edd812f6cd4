#pragma once
/// The clock of a program's moves, for any arm: how long a move between two
/// waypoints and a gripper event take at a speed level SP 0..9, and the
/// fraction of a move done at a time. It is the RV-M1 drive unit's timing
/// (docs/movemaster.md) with any arm's top speeds (RobotModel::joint_speed),
/// and the one clock physics, sim, verify, the window's timeline and the
/// trajectory exports count; the unit's state machine
/// (movemaster/drive_unit.hpp) times its commands with it.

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
/// (Program::joint_speed), or null for the RV-M1's (bundled_rv_m1_model's).
const Joints* program_top_speed(const Program& program);

/// The TI [s] that `vdt export` writes after each GC and GO by default, and
/// so the dwell unit_program_duration and the physical run count: 0.5 s.
inline constexpr double kUnitGripDwell = 0.5;

/// Time [s] a gripper event takes on the unit (closing: its GP's starting
/// time, 0.3 s at GP 10, 6, 3; opening `open_time` [s], the arm's GO time)
/// with the `grip_dwell` [s] (the TI) after it.
double unit_event_time(const GripperEvent& event, double grip_dwell, double open_time);

/// The time a program's arm takes to open its gripper [s]: its own
/// (Program::open_time), else the RV-M1's (unit_open_time).
double program_open_time(const Program& program);

/// Time [s] the drive unit takes to run `program` as `vdt export` writes it
/// at SP `speed`: each move between waypoints at the unit's speeds (joint
/// interpolation, or straight for MS), and for each gripper event its time
/// (closing: its GP's starting time, 0.3 s at GP 10, 6, 3; opening 0.4 s) plus
/// `grip_dwell` [s] (the TI after it).
double unit_program_duration(const Program& program, int speed, double grip_dwell = kUnitGripDwell);

}  // namespace vdt
