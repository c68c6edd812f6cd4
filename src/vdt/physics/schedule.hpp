#pragma once
/// The program as the drive unit runs it, for the physical simulation
/// (internal to physics): one move per waypoint, each from rest to rest at
/// the unit's speeds (program/drive_unit.hpp's clock, unit_segment_time),
/// and the gripper events at their waypoints.

#include <vector>

#include "vdt/program/program.hpp"
#include "vdt/robot/kinematics.hpp"

namespace vdt::physics::internal {

/// Time [s] in which the unit's joints reach their top speed at a level: no
/// figure is published (shared/reference/rv-m1.md gives the top speeds only),
/// so 0.2 s is assumed; it bounds a short move's acceleration.
inline constexpr double kUnitRampTime = 0.2;

/// One item of the run.
struct ScheduleItem {
  enum class Kind { Move, Close, Open } kind = Kind::Move;
  int waypoint = -1;              ///< the waypoint moved to, or the event's
  Joints q0{}, q1{};              ///< Move: from and to [rad]
  Motion motion = Motion::Joint;  ///< Move: joint interpolation or a straight line
  double duration = 0;            ///< [s]: a move's (move_duration), GO's; GC's nominal
  GripForce grip{};               ///< Close: the force GP set for it
};

/// The moves and events of `program` from the scene's start `q_start`, at SP `speed`.
std::vector<ScheduleItem> build_schedule(const Program& program, const RobotModel& robot,
                                         const Joints& q_start, int speed);

/// Time [s] of a move from `from` to `to` (`to`'s motion) from rest to rest:
/// the unit's time (unit_segment_time), or longer when the smooth profile
/// would exceed the joints' acceleration (top speed at the level over
/// kUnitRampTime).
double move_duration(const Waypoint& from, const Waypoint& to, int speed,
                     const Joints* top_speed = nullptr);

/// The fraction of a move done at fraction `tau` of its time: the smooth
/// profile 3 tau^2 - 2 tau^3 (at rest at both ends; peak acceleration 6 / T^2
/// of the distance).
double move_fraction(double tau);

}  // namespace vdt::physics::internal
