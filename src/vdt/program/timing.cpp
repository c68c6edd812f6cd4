#include "vdt/program/timing.hpp"

#include <algorithm>
#include <cmath>

#include "vdt/core/units.hpp"

namespace vdt {

double unit_open_time() {
  return bundled_rv_m1_model().go_time;
}

double unit_speed_fraction(int speed) {
  return (std::clamp(speed, 0, 9) + 1) / 10.0;
}

double unit_ramped_time(double distance, double top_speed) {
  // Accelerating and braking cover top_speed * kUnitRampTime between them.
  if (distance >= top_speed * kUnitRampTime)
    return distance / top_speed + kUnitRampTime;
  return 2.0 * std::sqrt(distance * kUnitRampTime / top_speed);
}

double unit_move_fraction(double t, double duration) {
  if (t <= 0 || duration <= 0)
    return duration <= 0 ? 1.0 : 0.0;
  if (t >= duration)
    return 1.0;
  // The ramp, and the cruising rate that covers the whole move in `duration`.
  const double ramp = std::min(kUnitRampTime, 0.5 * duration);
  const double rate = 1.0 / (duration - ramp);
  if (t < ramp)
    return 0.5 * rate * t * t / ramp;
  if (t > duration - ramp)
    return 1.0 - 0.5 * rate * (duration - t) * (duration - t) / ramp;
  return rate * (t - 0.5 * ramp);
}

double unit_joint_move_time(const Joints& a, const Joints& b, int speed, const Joints* top_speed) {
  double t = 0;
  for (size_t j = 0; j < a.size(); ++j) {
    const double top = top_speed ? (*top_speed)[j] : bundled_rv_m1_model().joint_speed[j];
    t = std::max(t, unit_ramped_time(std::abs(b[j] - a[j]), top * unit_speed_fraction(speed)));
  }
  return t;
}

double unit_straight_move_time(const Joints& a, const Joints& b, double path_m, int speed,
                               const Joints* top_speed) {
  return std::max(unit_joint_move_time(a, b, speed, top_speed),
                  unit_ramped_time(path_m, kUnitTopPathSpeed * unit_speed_fraction(speed)));
}

double unit_segment_time(const Waypoint& from, const Waypoint& to, int speed,
                         const Joints* top_speed) {
  return to.motion == Motion::Straight
             ? unit_straight_move_time(from.q, to.q, (to.pose.p_WT - from.pose.p_WT).norm(), speed,
                                       top_speed)
             : unit_joint_move_time(from.q, to.q, speed, top_speed);
}

double unit_event_time(const GripperEvent& event, double grip_dwell, double open_time) {
  return (event.action == GripperAction::Close ? event.grip.start_time : open_time) + grip_dwell;
}

double program_open_time(const Program& program) {
  return program.open_time > 0 ? program.open_time : unit_open_time();
}

const Joints* program_top_speed(const Program& program) {
  return program.joint_speed.size() == program.joint_prismatic.size() &&
                 !program.joint_prismatic.empty()
             ? &program.joint_speed
             : nullptr;
}

double unit_program_duration(const Program& program, int speed, double grip_dwell) {
  double t = 0;
  const auto& w = program.waypoints;
  for (size_t i = 1; i < w.size(); ++i)
    t += unit_segment_time(w[i - 1], w[i], speed, program_top_speed(program));
  for (const GripperEvent& e : program.events)
    t += unit_event_time(e, grip_dwell, program_open_time(program));
  return t;
}

}  // namespace vdt
