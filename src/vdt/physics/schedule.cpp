#include "vdt/physics/schedule.hpp"

#include <algorithm>
#include <cmath>

#include "vdt/program/drive_unit.hpp"
#include "vdt/sim/cell.hpp"

namespace vdt::physics::internal {

namespace {

// Peak acceleration of move_fraction's profile, in distances per T^2.
constexpr double kProfilePeakAcceleration = 6.0;

}  // namespace

double move_fraction(double tau) {
  const double s = std::clamp(tau, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

double move_duration(const Waypoint& from, const Waypoint& to, int speed, const Joints* top_speed) {
  double t = unit_segment_time(from, to, speed, top_speed);
  // Each joint's top speed at this level from the unit's own timing of a
  // one-radian move, and the acceleration that reaches it in kUnitRampTime.
  for (size_t j = 0; j < from.q.size(); ++j) {
    Joints unit(static_cast<int>(from.q.size()));
    unit[j] = 1.0;
    const double top = 1.0 / unit_joint_move_time(Joints(unit.size()), unit, speed, top_speed);
    const double acceleration = top / kUnitRampTime;
    t = std::max(t,
                 std::sqrt(kProfilePeakAcceleration * std::abs(to.q[j] - from.q[j]) / acceleration));
  }
  return t;
}

std::vector<ScheduleItem> build_schedule(const Program& program, const RobotModel& robot,
                                         const Joints& q_start, int speed) {
  std::vector<ScheduleItem> items;
  const EventsByWaypoint events = index_events(program);
  // The arm's start as a waypoint, for the unit's time of the first move.
  Waypoint from;
  from.q = q_start;
  from.pose = tool_pose5(robot, q_start);
  for (size_t i = 0; i < program.waypoints.size(); ++i) {
    const Waypoint& w = program.waypoints[i];
    const int index = static_cast<int>(i);
    ScheduleItem move;
    move.waypoint = index;
    move.q0 = from.q;
    move.q1 = w.q;
    move.motion = w.motion;
    move.duration = move_duration(from, w, speed, program_top_speed(program));
    items.push_back(move);
    from = w;
    const auto [first, last] = events.equal_range(index);
    for (auto it = first; it != last; ++it) {
      ScheduleItem e;
      e.kind = it->second->action == GripperAction::Close ? ScheduleItem::Kind::Close
                                                          : ScheduleItem::Kind::Open;
      e.waypoint = index;
      e.q0 = e.q1 = w.q;
      e.grip = it->second->grip;
      e.duration = unit_event_time(*it->second, 0);
      items.push_back(e);
    }
  }
  return items;
}

}  // namespace vdt::physics::internal
