#include "vdt/viz/program_state.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "vdt/core/error.hpp"
#include "vdt/core/units.hpp"
#include "vdt/sim/cell.hpp"

namespace vdt::viz {

namespace {
// Times this close outside the program's range are at its ends [s].
constexpr double kTimeSlack = 1e-9;
}  // namespace

namespace {

// The waypoints' held names must name scene objects.
void check_held_names(const Program& program, const Scene& scene) {
  for (size_t k = 0; k < program.waypoints.size(); ++k) {
    const std::string& held = program.waypoints[k].held;
    if (!held.empty() && scene.find(held) < 0)
      throw InputError({"", 0, "waypoints[" + std::to_string(k) + "].held"},
                       "object \"" + held + "\" is not in the scene " + scene.source);
  }
}

// Joints at fraction s of the motion from a to b, as sim/motion.hpp moves the arm.
Joints joints_between(const RobotModel& robot, const Waypoint& a, const Waypoint& b, double s) {
  Joints q;
  if (b.motion == Motion::Straight && s > 0) {
    const IkResult ik =
        straight_motion_at(robot, tool_pose(robot, a.q), tool_pose(robot, b.q), s, a.q);
    if (ik.ok())
      return ik.q;
  }
  for (int k = 0; k < kNumJoints; ++k)
    q[k] = (1 - s) * a.q[k] + s * b.q[k];
  return q;
}

}  // namespace

ProgramInstant program_state_at(const RobotModel& robot, const Program& program, const Scene& scene,
                                double t, std::vector<Isometry3d>& X_WO) {
  const std::vector<Waypoint>& w = program.waypoints;
  if (w.empty())
    throw InputError({"", 0, "--time"}, "the program has no waypoints");
  const double t_first = w.front().t, t_last = w.back().t;
  if (!std::isfinite(t) || t < t_first - kTimeSlack || t > t_last + kTimeSlack) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%g s lies outside the program's time range [%g, %g] s", t,
                  t_first, t_last);
    throw InputError({"", 0, "--time"}, buf);
  }
  check_held_names(program, scene);
  // The segment [w[i].t, w[i + 1].t] holding t (the last waypoint at its time).
  const auto after = std::upper_bound(w.begin(), w.end(), t,
                                      [](double time, const Waypoint& p) { return time < p.t; });
  const int i = std::max(0, static_cast<int>(after - w.begin()) - 1);
  const int j = std::min(i + 1, static_cast<int>(w.size()) - 1);

  // The cell replayed through waypoint i and its gripper events (sim/cell.hpp).
  Cell cell(robot, scene);
  const EventsByWaypoint events = index_events(program);
  const auto ignore = [](const GripperEvent&, auto&&) {};
  for (int k = 0; k <= i; ++k) {
    cell.pose(w[k].q);
    const auto [first, last] = events.equal_range(k);
    cell.run_events(first, last, GripperOptions{}, ignore, ignore);
  }
  // Then along the motion to w[j], in time.
  ProgramInstant out;
  out.segment = i;
  const double span = w[j].t - w[i].t;
  const double s = span > 0 ? std::clamp((t - w[i].t) / span, 0.0, 1.0) : 0.0;
  out.q = joints_between(robot, w[i], w[j], s);
  cell.pose(out.q);
  out.finger_travel = cell.gripper.travel;
  out.held = cell.gripper.held;
  X_WO.resize(scene.objects.size());
  for (size_t k = 0; k < scene.objects.size(); ++k)
    X_WO[k] = cell.object_pose(static_cast<int>(k));
  return out;
}

hand::HandPose hand_on_robot(const RobotModel& robot, const RobotFrames& frames, double flex,
                             const hand::HandModel& model) {
  // The palm (its face is -z of P) against the hand's -z face, turned about
  // the approach axis so that it faces the hand, its centre 10 mm behind the
  // flange (towards the wrist): the fingers curl around the hand's lower edge.
  const hand::RigidPartSpec& palm = model.spec().rigid[hand::kPalmPart];
  double bottom_z = -0.018;
  const Component& hand_component = robot.components[robot.hand_index];
  if (!hand_component.geometry.empty()) {
    const Geometry& g = hand_component.geometry.front();
    bottom_z = g.X_LG.translation().z() - g.half_extents().z();
  }
  const double palm_z = bottom_z - palm.half_extents.z() + palm.p_PG.z();
  const Isometry3d X_FP = make_pose(Vector3d(-0.01, 0, palm_z), rot_x(kPi));
  const std::array<double, 5> bend{flex, flex, flex, flex, flex};
  return hand::pose_hand(model, frames.X_WL[robot.hand_index] * X_FP, bend);
}

}  // namespace vdt::viz
