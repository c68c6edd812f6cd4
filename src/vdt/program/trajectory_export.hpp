#pragma once
/// Post processors for any arm (issue 26), siblings of the MOVEMASTER export:
/// a joint trajectory (CSV or JSON) with times at the arm's joint speeds, and
/// URScript for a 6-axis Universal Robots arm. Each reads a program and the
/// robot description and writes text (docs/robots.md gives the formats).

#include <string>

#include "vdt/program/program.hpp"

namespace vdt {

/// Times of a program's waypoints on the arm [s], from 0: each move takes
/// unit_segment_time at the arm's top speeds (RobotModel::joint_speed) times
/// the speed fraction of `speed` (0..9, as SP: (speed + 1) / 10), and each
/// gripper event at a waypoint its time (a close its GP start time, an open
/// the description's GO time) before the arm moves on.
std::vector<double> trajectory_times(const Program& program, const RobotModel& robot, int speed);

/// CSV: a header `t_s,<joint names>` then one row a waypoint, times rising,
/// revolute joints in degrees, prismatic ones in millimetres.
std::string export_joint_csv(const Program& program, const RobotModel& robot, int speed);

/// JSON "vdt-joint-trajectory" version 1: units, robot, joint names and
/// kinds, one point a waypoint {t_s, joints} and the gripper events
/// {t_s, waypoint, action, object}.
std::string export_joint_json(const Program& program, const RobotModel& robot, int speed);

/// URScript (a `.script` for a UR controller): one `movej` (joint moves, in
/// rad) or `movel` (straight moves, the tool link's pose p[x, y, z, rx, ry,
/// rz] in m and a rotation vector, in the frame of the URDF's link "base"
/// when there is one, else the root link) a waypoint, each with the speed
/// it was taught at (its joint or path change over its taught time, at most
/// the arm's top speed), and the gripper's close and open as calls of the
/// hook functions vdt_gripper_close() and vdt_gripper_open() defined at the
/// top, to be replaced by the user's gripper commands. Throws InputError when
/// the arm does not have exactly six revolute joints.
std::string export_urscript(const Program& program, const RobotModel& robot);

}  // namespace vdt
