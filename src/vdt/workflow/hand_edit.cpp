#include "vdt/workflow/hand_edit.hpp"

#include <cmath>

#include "vdt/teach/live.hpp"

namespace vdt::workflow {

namespace {

/// A joint change above this moves the waypoint [rad]; below, the IK's own
/// rounding at an unmoved palm.
constexpr double kMovedJointChange = 1e-9;

/// World-axis-aligned box [m] of the robot's hand component at `frames`
/// (what teaching's binding test touches: the hand's collision body).
AlignedBox3d robot_hand_box(const RobotModel& robot, const RobotFrames& frames) {
  AlignedBox3d box;
  const Component& hand = robot.components[robot.hand_index];
  for (const Geometry& g : hand.geometry) {
    const Isometry3d X_WG = frames.X_WL[robot.hand_index] * g.X_LG;
    const Vector3d h = g.half_extents();
    for (int corner = 0; corner < 8; ++corner) {
      const Vector3d p_G((corner & 1) ? h.x() : -h.x(), (corner & 2) ? h.y() : -h.y(),
                         (corner & 4) ? h.z() : -h.z());
      box.extend(X_WG * p_G);
    }
  }
  return box;
}

}  // namespace

Isometry3d palm_on_hand_at(const RobotModel& robot, const Joints& q) {
  return palm_on_robot_hand(robot, tool_pose(robot, q));
}

HandEdit::HandEdit(const RobotModel& robot, int index, const Joints& q, double opening,
                   const TeachOptions& options)
    : robot_(&robot),
      index_(index),
      q_(q),
      opening_(opening),
      options_(options),
      gesture_(options.gesture),
      filter_(options.filter_params) {
  frames_.resize(robot);
}

std::optional<Pose5> HandEdit::step(const hand::HandSample& sample) {
  // A dropout: hold still (the hold ends after teaching's dropout time).
  if (!sample.valid) {
    if (bound_ && sample.t - last_valid_t_ > options_.dropout_hold)
      bound_ = false;
    return std::nullopt;
  }
  // The hand, its palm filtered as teaching filters it.
  if (options_.filter && last_valid_t_ >= 0 && sample.t - last_valid_t_ > options_.filter_reset_gap)
    filter_.reset();
  hand::HandSample s = sample;
  if (options_.filter && sample.t > last_valid_t_)
    s.X_WP = filter_.filter(sample.t, sample.X_WP);
  last_valid_t_ = sample.t;
  const hand::Gesture gesture = gesture_.update(s);
  hand_ = hand::pose_hand(hand_model_, s);
  has_hand_ = true;

  // Take hold as teaching binds; let go on the open gesture.
  forward_kinematics(*robot_, q_, opening_, frames_);
  if (!bound_) {
    if (gesture == hand::Gesture::Grasp &&
        hand::palm_box_world(hand_).intersects(robot_hand_box(*robot_, frames_))) {
      bound_ = true;
      moved_ = false;
      X_PT_ = s.X_WP.inverse() * frames_.X_WT;
      X_PT_raw_ = sample.X_WP.inverse() * frames_.X_WT;
    }
    return std::nullopt;
  }
  if (gesture == hand::Gesture::Open) {
    // Let go: the filter's lag caught up, so the tool ends where the hand
    // (unfiltered) has moved it, however soon after the motion it lets go.
    follow(sample.X_WP * X_PT_raw_);
    bound_ = false;
    if (moved_)
      return pose();
    return std::nullopt;
  }
  follow(s.X_WP * X_PT_);
  return std::nullopt;
}

void HandEdit::follow(const Isometry3d& X_WT_goal) {
  // Teaching's projection and IK: only poses the arm can take within its ranges.
  const Isometry3d projected =
      robot_->closed_form() ? project_to_5dof(X_WT_goal, q_[0]) : X_WT_goal;
  const IkResult ik = solve_ik(*robot_, projected, q_);
  if (!ik.ok()) {
    rejected_ = ik.message(*robot_);
    return;
  }
  rejected_.clear();
  for (size_t j = 0; j < q_.size(); ++j)
    moved_ = moved_ || std::abs(ik.q[j] - q_[j]) > kMovedJointChange;
  q_ = ik.q;
}

}  // namespace vdt::workflow
