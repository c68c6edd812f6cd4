#pragma once
/// The simulated robot cell: a scene's collision world, the robot's joints
/// and its gripper, stepped by the rules of sim/motion.hpp and
/// sim/gripper.hpp. Verification, refinement's shortcut check, the pictures
/// of a program and the window's replay all replay programs on a Cell.

#include <map>
#include <vector>

#include "vdt/program/program.hpp"
#include "vdt/sim/gripper.hpp"
#include "vdt/sim/motion.hpp"

namespace vdt {

/// A program's gripper events by the waypoint they happen at, in program order.
using EventsByWaypoint = std::multimap<int, const GripperEvent*>;
/// Indexes `program`'s events (pointers into it: the program must outlive the index).
EventsByWaypoint index_events(const Program& program);

/// The robot cell's state over a robot and a scene (both must outlive it).
/// Copyable: a copy shares the collision shapes and copies the poses.
class Cell {
 public:
  Cell(const RobotModel& robot, const Scene& scene);

  const RobotModel& robot() const { return *robot_; }
  const Scene& scene() const { return *scene_; }

  /// Poses the robot (and the held part) at joints q [rad].
  void pose(const Joints& q);
  /// Takes the state of `other`, a cell over the same robot and scene (a
  /// copy of this one): joints, gripper, frames and every body's pose.
  void copy_state_from(const Cell& other);
  /// GC at the present joints; returns the held object or -1.
  int close(const GripperOptions& options = {});
  /// GO at the present joints.
  Release open(const GripperOptions& options = {});
  /// Runs the events in [first, last) at the present joints; `on_close(e,
  /// held)` and `on_open(e, release)` report each.
  template <typename OnClose, typename OnOpen>
  void run_events(EventsByWaypoint::const_iterator first, EventsByWaypoint::const_iterator last,
                  const GripperOptions& options, OnClose&& on_close, OnOpen&& on_open) {
    for (auto it = first; it != last; ++it) {
      if (it->second->action == GripperAction::Close)
        on_close(*it->second, close(options));
      else
        on_open(*it->second, open(options));
    }
  }
  /// World box of the robot's hand, what the operator's palm binds to (paper
  /// section 3.2): the hand component's; for an arm whose tool link has no
  /// shape, its fingers' and the nearest link above with one (the flange).
  AlignedBox3d hand_box() const;
  /// Pose of scene object i [m].
  const Isometry3d& object_pose(int i) const { return world.pose(world.object_body(i)); }

  CollisionWorld world;       ///< poses of every body
  RobotCollisionRules rules;  ///< what the moving robot must not touch
  GripperState gripper;       ///< the fingers and the held part
  RobotFrames frames;         ///< forward kinematics at q
  Joints q{};                 ///< the robot's joints [rad]

 private:
  const RobotModel* robot_;
  const Scene* scene_;
};

}  // namespace vdt
