#include "vdt/viz/program_state.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "vdt/core/error.hpp"
#include "vdt/core/units.hpp"

namespace vdt::viz {

ProgramInstant program_state_at(const RobotModel& robot, const Program& program, const Scene& scene,
                                double t, std::vector<Isometry3d>& X_WO) {
  const std::vector<Waypoint>& w = program.waypoints;
  if (w.empty())
    throw InputError({"", 0, "--time"}, "the program has no waypoints");
  const double t_first = w.front().t, t_last = w.back().t;
  if (!std::isfinite(t) || t < t_first - 1e-9 || t > t_last + 1e-9) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%g s lies outside the program's time range [%g, %g] s", t,
                  t_first, t_last);
    throw InputError({"", 0, "--time"}, buf);
  }
  // The segment [w[i].t, w[i + 1].t] holding t (the last waypoint at its time).
  const auto after = std::upper_bound(w.begin(), w.end(), t,
                                      [](double time, const Waypoint& p) { return time < p.t; });
  const int i = std::max(0, static_cast<int>(after - w.begin()) - 1);
  const int j = std::min(i + 1, static_cast<int>(w.size()) - 1);

  // Joints and opening, linear in time between w[i] and w[j].
  ProgramInstant out;
  out.segment = i;
  const double span = w[j].t - w[i].t;
  const double s = span > 0 ? std::clamp((t - w[i].t) / span, 0.0, 1.0) : 0.0;
  for (int k = 0; k < kNumJoints; ++k)
    out.q[k] = (1 - s) * w[i].q[k] + s * w[j].q[k];
  const double opening = (1 - s) * w[i].opening + s * w[j].opening;
  out.finger_travel = {0.5 * opening, 0.5 * opening};

  // Objects: replay the held runs up to waypoint i, then ride along to t.
  X_WO.resize(scene.objects.size());
  for (size_t k = 0; k < scene.objects.size(); ++k)
    X_WO[k] = scene.objects[k].X_WO;
  int held = -1;
  Isometry3d X_TO = Isometry3d::Identity();
  for (int k = 0; k <= i; ++k) {
    int now = -1;
    if (!w[k].held.empty()) {
      now = scene.find(w[k].held);
      if (now < 0)
        throw InputError({"", 0, "waypoints[" + std::to_string(k) + "].held"},
                         "object \"" + w[k].held + "\" is not in the scene " + scene.source);
    }
    const Isometry3d X_WT = tool_pose(robot, w[k].q);
    if (now >= 0 && now != held)
      X_TO = X_WT.inverse() * X_WO[now];
    if (now >= 0)
      X_WO[now] = X_WT * X_TO;
    held = now;
  }
  if (held >= 0)
    X_WO[held] = tool_pose(robot, out.q) * X_TO;
  out.held = held;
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
