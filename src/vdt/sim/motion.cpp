#include "vdt/sim/motion.hpp"

#include <algorithm>
#include <cmath>

namespace vdt {

int joint_motion_steps(const RobotModel& robot, const Joints& q0, const Joints& q1,
                       const MotionOptions& options) {
  // The robot's bound on the TCP's path (robot/kinematics.hpp; none for
  // most arms): a motion short by it is one step without FK.
  const double path_bound = tool_path_bound(robot, q0, q1);
  Joints mid = q0;
  double dq = 0;
  for (size_t j = 0; j < q0.size(); ++j) {
    mid[j] = 0.5 * (q0[j] + q1[j]);
    dq = std::max(dq, std::abs(q1[j] - q0[j]));
  }
  if (path_bound <= options.max_step && dq <= options.max_joint_step)
    return 1;
  const Vector3d p0 = tool_pose(robot, q0).translation();
  const Vector3d pm = tool_pose(robot, mid).translation();
  const Vector3d p1 = tool_pose(robot, q1).translation();
  const double path = (pm - p0).norm() + (p1 - pm).norm();
  return std::max(
      1,
      static_cast<int>(std::ceil(std::max(path / options.max_step, dq / options.max_joint_step))));
}

int straight_motion_steps(const Isometry3d& X0, const Isometry3d& X1,
                          const MotionOptions& options) {
  const double length = (X1.translation() - X0.translation()).norm();
  const double angle = rotation_angle_between(X0.linear(), X1.linear());
  return std::max(1, static_cast<int>(std::ceil(
                         std::max(length / options.max_step, angle / options.max_joint_step))));
}

int motion_steps(const RobotModel& robot, const MotionSegment& segment,
                 const MotionOptions& options) {
  if (segment.motion() == Motion::Straight)
    return straight_motion_steps(tool_pose(robot, segment.start()), tool_pose(robot, segment.end()),
                                 options);
  return joint_motion_steps(robot, segment.start(), segment.end(), options);
}

}  // namespace vdt
