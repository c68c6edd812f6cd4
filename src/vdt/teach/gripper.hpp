#pragma once
/// The gripper's rules (paper section 3.3), shared by teaching and by
/// verification by replay: fingers close until they touch, an object that
/// both fingers touch inside the grasp zone is attached, a released object
/// settles straight down.

#include <array>

#include "vdt/world/collision.hpp"

namespace vdt {

/// The gripper's state.
struct GripperState {
  std::array<double, 2> travel{0.03, 0.03};  ///< each finger's travel from the centre [m]
  enum class Motion { Idle, Closing, Opening } motion = Motion::Idle;
  std::array<bool, 2> touching{false, false};  ///< the finger stopped on an object
  std::array<int, 2> touched_object{-1, -1};   ///< which object each finger touches
  int held = -1;                               ///< object index attached, -1 = none
  Isometry3d X_TO = Isometry3d::Identity();    ///< held object's pose in T

  double opening() const { return travel[0] + travel[1]; }
};

/// Moves each finger that has not stopped `step` [m] towards the centre; a
/// finger that would enter an object stops at first contact (within
/// `resolution` [m]) and records it. The robot bodies of `world` are left
/// posed for q and the new travel. Returns true when both fingers have
/// stopped (touching, or fully closed). `scratch` is a workspace sized for robot.
bool close_fingers(const RobotModel& robot, CollisionWorld& world, const Joints& q,
                   GripperState& gripper, double step, double resolution, RobotFrames& scratch);

/// After closing: attaches the object both fingers touch when it is movable
/// and meets the grasp zone (the box between the fingers, in T) and sets
/// X_TO from the tool pose X_WT. Returns the object's index, or -1.
int attach_grasped(const RobotModel& robot, const Scene& scene, const CollisionWorld& world,
                   const Isometry3d& X_WT, GripperState& gripper);

/// The pose of a scene object in the scene file's convention: position of the
/// bottom-face centre [m] and roll-pitch-yaw [rad].
struct ObjectPlacement {
  Vector3d position;
  Vector3d rpy;
};
ObjectPlacement placement(const Isometry3d& X_WO);

/// The release settling rule shared by teaching and verification: moves
/// object `object` straight down until it rests on what is below it (another
/// object or the table), never into a penetration. Returns the drop [m].
double settle_object(CollisionWorld& world, int object, double resolution = 1e-6);

}  // namespace vdt
