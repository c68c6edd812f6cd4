#pragma once
/// How the arm moves between two waypoints, the one definition that teaching
/// (to check what it records), verification by replay, refinement's shortcut
/// check and the pictures of a program use: joint interpolation (MO, MJ) or a
/// straight TCP line (MS), in steps no longer than the limits, each step a
/// configuration that is checked.

#include <optional>

#include "vdt/program/program.hpp"
#include "vdt/robot/kinematics.hpp"

namespace vdt {

/// The largest TCP travel between checked configurations [m]: 1 mm.
inline constexpr double kMotionMaxStep = 0.001;
/// The largest joint change between checked configurations [rad]: 0.5 deg.
inline constexpr double kMotionMaxJointStep = 0.00872664626;

/// Step limits of a motion.
struct MotionOptions {
  double max_step = kMotionMaxStep;             ///< TCP travel between configurations [m]
  double max_joint_step = kMotionMaxJointStep;  ///< joint change between them [rad]
};

/// Number of steps of a joint-interpolated motion from q0 to q1 (at least 1):
/// the TCP path estimated through the midpoint, over the step limits.
int joint_motion_steps(const RobotModel& robot, const Joints& q0, const Joints& q1,
                       const MotionOptions& options);

/// Number of steps of a straight TCP line between the tool poses X0 and X1.
int straight_motion_steps(const Isometry3d& X0, const Isometry3d& X1, const MotionOptions& options);

/// The configuration at fraction s in (0, 1] of a straight TCP line from X0 to
/// X1, solved from the previous configuration q_prev.
IkResult straight_motion_at(const RobotModel& robot, const Isometry3d& X0, const Isometry3d& X1,
                            double s, const Joints& q_prev);

/// Visits every configuration of the motion from q0 to q1 (q0 excluded, q1
/// reached at s = 1) as `visit(q, s)`; `visit` returns false to stop early.
/// Returns the IK failure when a straight line leaves the reach (visiting
/// stops there), else nothing.
template <typename Visit>
std::optional<IkResult> for_each_motion_step(const RobotModel& robot, const Joints& q0,
                                             const Joints& q1, Motion motion,
                                             const MotionOptions& options, Visit&& visit) {
  if (motion == Motion::Straight) {
    const Isometry3d X0 = tool_pose(robot, q0), X1 = tool_pose(robot, q1);
    const int n = straight_motion_steps(X0, X1, options);
    Joints q = q0;
    for (int k = 1; k <= n; ++k) {
      const double s = static_cast<double>(k) / n;
      const IkResult ik = straight_motion_at(robot, X0, X1, s, q);
      if (!ik.ok())
        return ik;
      q = ik.q;
      if (!visit(static_cast<const Joints&>(q), s))
        return std::nullopt;
    }
    return std::nullopt;
  }
  const int n = joint_motion_steps(robot, q0, q1, options);
  for (int k = 1; k <= n; ++k) {
    const double s = static_cast<double>(k) / n;
    Joints q;
    for (int j = 0; j < kNumJoints; ++j)
      q[j] = q0[j] + s * (q1[j] - q0[j]);
    if (!visit(static_cast<const Joints&>(q), s))
      return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace vdt
