#pragma once
/// States to draw that no teaching session gives: a taught program at some
/// time, and the operator's hand resting on the robot's hand for pictures
/// without a hand sensor.

#include <array>
#include <vector>

#include "vdt/hand/hand_model.hpp"
#include "vdt/program/program.hpp"
#include "vdt/world/scene.hpp"

namespace vdt::viz {

/// The robot at one time of a program.
struct ProgramInstant {
  Joints q{};                                 ///< joints [rad]
  std::array<double, 2> finger_travel{0, 0};  ///< each finger's travel from the centre [m]
  int held = -1;                              ///< scene object riding with the gripper, -1 none
  int segment = 0;                            ///< waypoint at or before t
};

/// The program's state at time `t` [s], as the robot cell simulation
/// (sim/) replays it: the gripper events up to the waypoint at or before t
/// grasp and release (a released part settles), then the arm moves towards
/// the next waypoint (joints linear in time; a straight segment along its
/// line). The scene's objects in `X_WO` (resized to one pose per object,
/// [m]). Throws InputError (field "--time") for a program without waypoints
/// or a t outside [first, last waypoint time], and (field
/// "waypoints[i].held") for a held object the scene lacks.
ProgramInstant program_state_at(const RobotModel& robot, const Program& program, const Scene& scene,
                                double t, std::vector<Isometry3d>& X_WO);

/// The operator's right hand holding the robot's hand, as in a binding: the
/// palm against the hand's -z face (F's -z; from below when the arm points
/// forward, from the robot's side when it points down), facing it, the
/// fingers along the approach axis, bent by `flex` [0, 1] around the hand's
/// edge. `frames` from forward_kinematics.
hand::HandPose hand_on_robot(const RobotModel& robot, const RobotFrames& frames, double flex = 0.5,
                             const hand::HandModel& model = hand::HandModel());

}  // namespace vdt::viz
