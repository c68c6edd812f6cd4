#pragma once
/// The robot description as URDF (ROS's Unified Robot Description Format),
/// so that RViz, MoveIt or any URDF tool loads the same arm: one link per
/// component with its shapes (collision and visual, the component's colour),
/// one joint per parent-child pair: the chain joints revolute or prismatic
/// with their ranges and top speeds, the fingers prismatic at half the
/// gripper's speed each (the second mimics the first: the coupled jaws), the
/// rest fixed; boxes, cylinders, spheres and meshes (the resolved file); the
/// default fingers vdt gives an arm without any are left out (read back, it
/// gets them again). SI units (metres, radians) as URDF requires.

#include <string>

#include "vdt/robot/robot_model.hpp"

namespace vdt {

/// The URDF text of `robot` (a robot named robot.name). A description with
/// several root components gets a "world" link they are fixed to. Each joint's
/// velocity limit is the description's top speed (RobotModel::joint_speed),
/// each finger's half the opening's speed (RobotModel::finger_speed).
std::string robot_to_urdf(const RobotModel& robot);

}  // namespace vdt
