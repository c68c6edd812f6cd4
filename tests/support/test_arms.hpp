#pragma once
// The public arms of tests/data/robots (a UR5, a Panda, a Kinova JACO2) and
// programs taught on any of them, built by forward kinematics from given
// joints. Header-only: it needs the test's VDT_TEST_DATA_DIR.

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

#include "vdt/core/units.hpp"
#include "vdt/program/program.hpp"
#include "vdt/robot/arm_model.hpp"

namespace vdt::test {

/// The UR5's URDF, relative to tests/data/robots, and its tool link.
inline constexpr const char* kUr5Urdf = "ur5_description/urdf/ur5.urdf";
inline constexpr const char* kUr5ToolLink = "tool0";
/// The 7-axis Panda (its default tool link panda_hand_tcp).
inline constexpr const char* kPandaUrdf = "panda/urdf/panda.urdf";

/// A file of tests/data/robots by its relative path.
inline std::string test_arm_path(const std::string& relative) {
  return std::string(VDT_TEST_DATA_DIR) + "/robots/" + relative;
}

/// The arm at tests/data/robots/`relative` as a model, with `tool_link`
/// ("" for the URDF's default).
inline RobotModel load_test_arm(const std::string& relative, const std::string& tool_link = "") {
  return load_arm_model(test_arm_path(relative), UrdfOptions{tool_link, {}});
}

/// The UR5 (tool link tool0) copied into `dir` with a side file whose default
/// gripper opens and closes at `speed_mm_s` [mm/s].
inline RobotModel load_ur5_with_gripper_speed(const std::filesystem::path& dir,
                                              double speed_mm_s) {
  std::filesystem::copy(test_arm_path("ur5_description"), dir / "ur5_description",
                        std::filesystem::copy_options::recursive);
  std::ofstream(dir / "ur5_description/urdf/ur5.vdt.json")
      << R"({"format": "vdt-arm", "version": 1, "units": {"length": "mm", "angle": "deg"},)"
      << R"( "tool_link": "tool0", "gripper": {"speed": )" << speed_mm_s << "}}";
  return load_arm_model((dir / "ur5_description/urdf/ur5.urdf").string(), UrdfOptions{});
}

/// Joints of `robot` [rad, or m for a prismatic joint] from their values at
/// the boundary (deg, or mm for a prismatic joint), as many as given.
inline Joints joints_at_boundary(const RobotModel& robot, std::initializer_list<double> values) {
  Joints q(static_cast<int>(values.size()));
  int j = 0;
  for (const double v : values) {
    const bool mm = j < static_cast<int>(robot.joint_prismatic.size()) && robot.joint_prismatic[j];
    q[j] = mm ? mm_to_m(v) : deg_to_rad(v);
    ++j;
  }
  return q;
}

/// A program for `robot` (its header by set_program_robot, no scene) with a
/// waypoint a second at each of `joints` [rad or m], its tcp their forward
/// kinematics, the fingers at `opening` [m]; "cube" is closed on at
/// waypoint 1, held from waypoint 2 and released at the last but one (so
/// give at least four).
inline Program program_at_joints(const RobotModel& robot, const std::vector<Joints>& joints,
                                 double opening, const std::string& source) {
  Program p;
  set_program_robot(p, robot);
  p.source = source;
  p.scene = nullptr;
  const int release = static_cast<int>(joints.size()) - 2;
  for (size_t i = 0; i < joints.size(); ++i) {
    Waypoint w;
    w.t = static_cast<double>(i);
    w.q = joints[i];
    w.pose = tool_pose5(robot, w.q);
    w.opening = opening;
    w.held = i >= 2 && static_cast<int>(i) <= release ? "cube" : "";  // as pick_and_place
    w.motion = i % 2 == 1 ? Motion::Straight : Motion::Joint;
    p.waypoints.push_back(w);
  }
  p.events = {{1.5, 1, GripperAction::Close, "cube"},
              {release + 0.5, release, GripperAction::Open, "cube"}};
  return p;
}

/// A four-waypoint program_at_joints for the 7-axis Panda (`panda` loaded
/// from kPandaUrdf), every joint inside its range.
inline Program panda_program(const RobotModel& panda) {
  return program_at_joints(panda,
                           {joints_at_boundary(panda, {10, -20, 15, -120, 5, 100, 40}),
                            joints_at_boundary(panda, {10, -10, 15, -130, 5, 110, 40}),
                            joints_at_boundary(panda, {-30, -20, 15, -120, 5, 100, 10}),
                            joints_at_boundary(panda, {-30, -10, 15, -130, 5, 110, 10})},
                           0.04, "test: Panda");
}

}  // namespace vdt::test
