#pragma once
/// The gripper's rules (paper section 3.3), the one definition that teaching,
/// verification by replay, pictures of a program and the window's replay all
/// use: on GC the RV-M1's coupled parallel jaws close together about the
/// hand's centre plane; a finger that touches a movable part first pushes it
/// towards the centre until the other finger touches it too (the part slides
/// with the finger), and the jaws stall where the push is blocked (the part
/// would sink into the table, another object or the robot) or where a finger
/// meets a fixture; an object that both fingers touch inside the grasp zone
/// is attached; on GO the held object is
/// released and settles straight down, and the fingers open fully at once
/// (the real hand opens fully on GO).

#include <array>

#include "vdt/world/collision.hpp"

namespace vdt {

/// The gripper's state.
struct GripperState {
  std::array<double, 2> travel{0.03, 0.03};  ///< each finger's travel from the centre [m]
  enum class Motion { Idle, Closing, Opening } motion = Motion::Idle;
  std::array<bool, 2> touching{false, false};  ///< the finger stopped on an object
  std::array<int, 2> touched_object{-1, -1};   ///< which object each finger touches
  bool stalled = false;  ///< the jaws stopped before both fingers touched (a blocked push, a fixture)
  int held = -1;                               ///< object index attached, -1 = none
  Isometry3d X_TO = Isometry3d::Identity();    ///< held object's pose in T

  double opening() const { return travel[0] + travel[1]; }
};

/// Rate of the collision checks while the jaws close [Hz]: one a period of a
/// 120 Hz hand tracker, as teaching and verification always used.
inline constexpr double kFingerCheckRate = 120.0;
/// A finger's travel between two collision checks while the jaws close at
/// `grip_speed` [m/s] (the opening's speed, both fingers together) [m]: half
/// of it over one check period.
constexpr double finger_step_at(double grip_speed) {
  return 0.5 * grip_speed / kFingerCheckRate;
}
/// finger_step_at the robot's RobotModel::finger_speed [m]: 1/6 mm for the
/// RV-M1's 40 mm/s.
double finger_step(const RobotModel& robot);
/// A finger's size along T's axes [m]: x its length along the approach, y
/// its thickness along the closing line, z its height. The RV-M1's fingers
/// are one box each; any arm's (URDF meshes, primitives) are measured over
/// their shapes, turned into T at the zero pose.
Vector3d finger_size(const RobotModel& robot);

/// How close to first contact a finger or a settling part stops [m].
inline constexpr double kContactResolution = 1e-6;

/// Step sizes of the gripper's simulation.
struct GripperOptions {
  double finger_step = 0;                  ///< finger travel between checks [m]; 0: the robot's (finger_step)
  double resolution = kContactResolution;  ///< first-contact bisection [m]
};

/// Closes the coupled jaws by `step` [m] (both fingers at one travel from
/// the centre plane). They stop at first contact (within `resolution` [m])
/// and record what each finger touches; while one finger alone touches a
/// movable part, the part moves with that finger (its pose in `world`
/// changes) until the other finger touches, and the jaws stall (`stalled`)
/// when the push is blocked or a finger alone touches a fixture. The robot
/// bodies of `world` are left posed for q and the new travel. Returns true
/// when the jaws have stopped (both touching, stalled, or fully closed).
/// `scratch` is a workspace sized for robot.
bool close_fingers(const RobotModel& robot, const Scene& scene, CollisionWorld& world,
                   const Joints& q, GripperState& gripper, double step, double resolution,
                   RobotFrames& scratch);

/// After closing: attaches the object both fingers touch when it is movable
/// and meets the grasp zone (the box between the fingers, in T) and sets
/// X_TO from the tool pose X_WT. Returns the object's index, or -1.
int attach_grasped(const RobotModel& robot, const Scene& scene, const CollisionWorld& world,
                   const Isometry3d& X_WT, GripperState& gripper);

/// GC at joints q: closes the coupled jaws (close_fingers) until both
/// fingers touch, they stall or they are fully closed, then attaches what
/// they grasp (a part pushed to the centre is attached where it ended). Returns the held object or -1.
/// The robot (and the held part) are left posed in `world`.
int close_gripper(const RobotModel& robot, const Scene& scene, CollisionWorld& world,
                  const Joints& q, GripperState& gripper, const GripperOptions& options,
                  RobotFrames& scratch);

/// What GO did to the part it let go.
struct Release {
  int object = -1;      ///< the part released, -1 when nothing was held
  double fall = 0;      ///< how far it settled [m]
  bool guided = false;  ///< it was let go inside a hole and slid down it (an insertion)
};

/// GO at joints q: releases the held part, which settles straight down, and
/// opens the fingers fully. The robot is left posed in `world`.
Release open_gripper(const RobotModel& robot, const Scene& scene, CollisionWorld& world,
                     const Joints& q, GripperState& gripper, const GripperOptions& options,
                     RobotFrames& scratch);

/// Poses the robot's components for q and the gripper's travel, and the held
/// part with the tool. `frames` receives the forward kinematics.
void pose_robot(const RobotModel& robot, CollisionWorld& world, const Joints& q,
                const GripperState& gripper, RobotFrames& frames);

/// The pose of a scene object in the scene file's convention: position of the
/// bottom-face centre [m] and roll-pitch-yaw [rad].
struct ObjectPlacement {
  Vector3d position;
  Vector3d rpy;
};
ObjectPlacement placement(const Isometry3d& X_WO);

/// The release settling rule: moves object `object` straight down until it
/// rests on what is below it (another object or the table), never into a
/// penetration. Returns the drop [m].
double settle_object(CollisionWorld& world, int object, double resolution = kContactResolution);

/// Whether object o's bottom centre lies inside some other object's hole
/// (within its radius of the axis, between its floor and its mouth).
bool in_a_hole(const Scene& scene, const CollisionWorld& world, int o);

}  // namespace vdt
