#pragma once
/// The robot description as URDF (ROS's Unified Robot Description Format),
/// so that RViz, MoveIt or any URDF tool loads the same arm: one link per
/// component with its shapes (collision and visual, the component's colour),
/// one joint per parent-child pair: J1..J5 revolute with their ranges, the
/// fingers prismatic (the second mimics the first: the coupled jaws), the
/// rest fixed. SI units (metres, radians) as URDF requires.

#include <string>

#include "vdt/robot/robot_model.hpp"

namespace vdt {

/// Top joint speeds J1..J5 [rad/s]: 120, 72, 109, 100, 163 deg/s (the
/// RV-M1's manual as quoted by tompa-lab/FORTRONIQ ar/rv-m1/rvm1_podaci.js,
/// see program/timing.hpp).
inline constexpr double kUrdfJointSpeedDegS[kNumJoints] = {120, 72, 109, 100, 163};
/// The fingers' speed [m/s]: half of the hand's 40 mm/s closing speed each
/// (sim/gripper.hpp's kFingerStep).
inline constexpr double kUrdfFingerSpeed = 0.020;

/// The URDF text of `robot` (a robot named robot.name). A description with
/// several root components gets a "world" link they are fixed to.
std::string robot_to_urdf(const RobotModel& robot);

}  // namespace vdt
