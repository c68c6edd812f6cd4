#include "vdt/physics/schedule.hpp"

#include "vdt/program/timing.hpp"
#include "vdt/sim/cell.hpp"

namespace vdt::physics::internal {

std::vector<ScheduleItem> build_schedule(const Program& program, const RobotModel& robot,
                                         const Joints& q_start, int speed, double grip_dwell) {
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
    move.duration = unit_segment_time(from, w, speed, program_top_speed(program));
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
      e.duration = unit_event_time(*it->second, grip_dwell, program_open_time(program));
      items.push_back(e);
    }
  }
  return items;
}

}  // namespace vdt::physics::internal
