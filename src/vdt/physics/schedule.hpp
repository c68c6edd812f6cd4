#pragma once
/// The program as the drive unit runs it, for the physical simulation
/// (internal to physics): one move per waypoint, each from rest to rest in
/// the unit's time (program/timing.hpp, unit_segment_time), and
/// the gripper events at their waypoints in theirs (unit_event_time with
/// the TI after each), so that the run lasts unit_program_duration.

#include <vector>

#include "vdt/program/program.hpp"
#include "vdt/robot/kinematics.hpp"

namespace vdt::physics::internal {

/// One item of the run.
struct ScheduleItem {
  enum class Kind { Move, Close, Open } kind = Kind::Move;
  int waypoint = -1;              ///< the waypoint moved to, or the event's
  Joints q0{}, q1{};              ///< Move: from and to [rad]
  Motion motion = Motion::Joint;  ///< Move: joint interpolation or a straight line
  double duration = 0;            ///< [s]: the unit's (unit_segment_time, unit_event_time)
  GripForce grip{};               ///< Close: the force GP set for it
};

/// The moves and events of `program` from the scene's start `q_start`, at SP
/// `speed`, with `grip_dwell` [s] (the TI) after each gripper event.
std::vector<ScheduleItem> build_schedule(const Program& program, const RobotModel& robot,
                                         const Joints& q_start, int speed, double grip_dwell);

}  // namespace vdt::physics::internal
