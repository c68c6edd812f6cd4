// Post processors for any arm (trajectory_export.hpp): the joint trajectory
// as CSV and JSON, timed at the arm's joint speeds, and URScript. What
// export_program refuses for which arm: movemaster/export_test.cpp.

#include "vdt/program/trajectory_export.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "support/test_arms.hpp"
#include "test_programs.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/program/timing.hpp"

namespace vdt {
namespace {

/// The speed the tests export at (SP-like 0..9: (4 + 1) / 10 of the top speeds).
constexpr int kSpeed = 4;
/// Decimals the exports write: 1e-6 s, deg.
constexpr double kWrittenTolerance = 1e-6;

// The lines of `text`.
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    out.push_back(line);
  return out;
}

// The comma-separated fields of a CSV line.
std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  std::string field;
  while (std::getline(in, field, ','))
    out.push_back(field);
  return out;
}

// How many times `needle` occurs in `text`.
int count_of(const std::string& text, const std::string& needle) {
  int n = 0;
  for (size_t pos = text.find(needle); pos != std::string::npos; pos = text.find(needle, pos + 1))
    ++n;
  return n;
}

class TrajectoryExport : public ::testing::Test {
 protected:
  RobotModel ur5 = test::load_test_arm(test::kUr5Urdf, test::kUr5ToolLink);
  // Five waypoints: 0 J, 1 S (close), 2 J, 3 S (open), 4 J.
  Program program = test::program_at_joints(
      ur5,
      {test::joints_at_boundary(ur5, {10, -80, 70, -60, -90, 30}),
       test::joints_at_boundary(ur5, {10, -70, 75, -95, -90, 30}),
       test::joints_at_boundary(ur5, {-35.5, -80, 70, -80, -90, 12.25}),
       test::joints_at_boundary(ur5, {-35.5, -72, 77, -95, -90, 12.25}),
       test::joints_at_boundary(ur5, {0, -90, 0, -90, 0, 0})},
      0.03, "test: UR5 pick and place");

  // The time of a joint move from waypoint i - 1 to i at kSpeed [s]: the
  // slowest joint from rest to rest at its speed, reached in the unit's ramp.
  double joint_move_time(size_t i) const {
    double t = 0;
    for (int j = 0; j < ur5.dof(); ++j)
      t = std::max(t, unit_ramped_time(
                          std::abs(program.waypoints[i].q[j] - program.waypoints[i - 1].q[j]),
                          ur5.joint_speed[j] * (kSpeed + 1) / 10.0));
    return t;
  }
};

TEST_F(TrajectoryExport, CsvHasAHeaderOfJointNamesAndARowAWaypointInDegrees) {
  const std::vector<std::string> lines = lines_of(export_joint_csv(program, ur5, kSpeed));
  ASSERT_EQ(lines.size(), program.waypoints.size() + 1);
  EXPECT_EQ(lines[0],
            "t_s,shoulder_pan_joint,shoulder_lift_joint,elbow_joint,wrist_1_joint,wrist_2_joint,"
            "wrist_3_joint");
  double previous = -1;
  for (size_t i = 0; i < program.waypoints.size(); ++i) {
    const std::vector<std::string> row = fields_of(lines[i + 1]);
    ASSERT_EQ(row.size(), 7u) << lines[i + 1];
    const double t = std::stod(row[0]);
    EXPECT_GT(t, previous) << "row " << i << ": times rise";
    previous = t;
    for (int j = 0; j < 6; ++j)
      EXPECT_NEAR(std::stod(row[j + 1]), rad_to_deg(program.waypoints[i].q[j]), kWrittenTolerance)
          << "row " << i << " Q" << j + 1;
  }
  // The first row at 0 s; waypoint 2 after its joint move at the joint speeds,
  // preceded by waypoint 1's close (its GP start time, 0.3 s).
  const std::vector<double> t = trajectory_times(program, ur5, kSpeed);
  EXPECT_EQ(fields_of(lines[1])[0], "0.000000");
  EXPECT_NEAR(t[2] - t[1], joint_move_time(2) + program.events[0].grip.start_time, 1e-12);
  EXPECT_NEAR(t[4] - t[3], joint_move_time(4) + ur5.go_time, 1e-12);
}

TEST_F(TrajectoryExport, JsonHasTheDocumentedFields) {
  const Json j = Json::parse(export_joint_json(program, ur5, kSpeed));
  EXPECT_EQ(j["format"], "vdt-joint-trajectory");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["units"], Json({{"time", "s"}, {"angle", "deg"}, {"length", "mm"}}));
  EXPECT_EQ(j["robot"]["name"], ur5.name);
  EXPECT_EQ(j["robot"]["urdf"], test::test_arm_path(test::kUr5Urdf));
  EXPECT_EQ(j["robot"]["tool_link"], "tool0");
  ASSERT_EQ(j["joint_names"].size(), 6u);
  EXPECT_EQ(j["joint_names"][0], "shoulder_pan_joint");
  EXPECT_EQ(j["joint_kinds"], Json(std::vector<std::string>(6, "revolute")));
  const std::vector<double> t = trajectory_times(program, ur5, kSpeed);
  ASSERT_EQ(j["points"].size(), program.waypoints.size());
  for (size_t i = 0; i < program.waypoints.size(); ++i) {
    const Json& point = j["points"][i];
    EXPECT_NEAR(point["t_s"].get<double>(), t[i], kWrittenTolerance) << i;
    ASSERT_EQ(point["joints"].size(), 6u);
    for (int k = 0; k < 6; ++k)
      EXPECT_NEAR(point["joints"][k].get<double>(), rad_to_deg(program.waypoints[i].q[k]),
                  kWrittenTolerance);
  }
  ASSERT_EQ(j["events"].size(), 2u);
  EXPECT_EQ(j["events"][0], Json({{"t_s", j["points"][1]["t_s"]},
                                  {"waypoint", 1},
                                  {"action", "close"},
                                  {"object", "cube"}}));
  EXPECT_EQ(j["events"][1]["action"], "open");
  EXPECT_EQ(j["events"][1]["waypoint"], 3);
}

TEST_F(TrajectoryExport, UrscriptHasAMoveAWaypointAndTheGripperHooksAtTheEvents) {
  const std::string script = export_urscript(program, ur5);
  EXPECT_NE(script.find("def vdt_gripper_close(start_time):"), std::string::npos);
  EXPECT_NE(script.find("def vdt_gripper_open():"), std::string::npos);
  EXPECT_EQ(count_of(script, "  movej("), 3);  // waypoints 0, 2, 4
  EXPECT_EQ(count_of(script, "  movel("), 2);  // waypoints 1, 3
  // The calls in order: each hook right after its waypoint's move.
  std::vector<std::string> calls;
  for (const std::string& line : lines_of(script))
    if (line.rfind("  movej(", 0) == 0 || line.rfind("  movel(", 0) == 0 ||
        line.rfind("  vdt_gripper_", 0) == 0)
      calls.push_back(line.substr(2, line.find('(') - 2));
  EXPECT_EQ(calls, (std::vector<std::string>{"movej", "movel", "vdt_gripper_close", "movej",
                                             "movel", "vdt_gripper_open", "movej"}));
  EXPECT_NE(script.find("  vdt_gripper_close(0.300)\n"), std::string::npos);
  // The first move in rad, the joints as taught.
  EXPECT_NE(script.find("movej([0.174533, -1.396263, 1.221730, -1.047198, -1.570796, 0.523599]"),
            std::string::npos)
      << script;
  EXPECT_NE(script.find("vdt_program()\n"), std::string::npos);
}

}  // namespace
}  // namespace vdt
