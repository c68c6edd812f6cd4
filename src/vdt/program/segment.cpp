#include "vdt/program/segment.hpp"

#include <algorithm>

namespace vdt {

MotionSegment::MotionSegment(const RobotModel& robot, const Joints& q0, const Joints& q1,
                             Motion motion)
    : robot_(&robot),
      q0_(q0),
      q1_(q1),
      motion_(motion),
      pose0_(tool_pose5(robot, q0)),
      pose1_(tool_pose5(robot, q1)) {}

Pose5 MotionSegment::line_pose(double s) const {
  // Position, pitch and roll each linear in s, as the unit interpolates its positions.
  Pose5 p;
  p.p_WT = pose0_.p_WT + s * (pose1_.p_WT - pose0_.p_WT);
  p.pitch = pose0_.pitch + s * (pose1_.pitch - pose0_.pitch);
  p.roll = pose0_.roll + s * (pose1_.roll - pose0_.roll);
  return p;
}

IkResult MotionSegment::at(double s) const {
  IkResult out;
  s = std::clamp(s, 0.0, 1.0);
  // The ends are the segment's own configurations.
  if (s <= 0.0 || s >= 1.0) {
    out.q = s <= 0.0 ? q0_ : q1_;
    return out;
  }
  // Joints linear in s: the joint move, and the straight line's IK seed.
  out.q = q0_;
  for (size_t j = 0; j < q0_.size(); ++j)
    out.q[j] = q0_[j] + s * (q1_[j] - q0_[j]);
  if (motion_ != Motion::Straight)
    return out;
  if (!robot_->closed_form()) {
    // Any arm: the TCP on the line, its orientation by slerp, the joints the
    // numeric IK's nearest to the interpolated ones.
    const Vector3d p = pose0_.p_WT + s * (pose1_.p_WT - pose0_.p_WT);
    const Quaterniond r = pose0_.quaternion.slerp(s, pose1_.quaternion);
    return solve_ik(*robot_, make_pose(p, r.toRotationMatrix()), out.q);
  }
  return solve_ik(*robot_, line_pose(s), out.q);
}

}  // namespace vdt
