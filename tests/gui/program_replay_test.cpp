// ProgramReplay: the play head plays, stops at the end, steps between
// waypoints and seeks within the program.

#include "program_replay.hpp"

#include <gtest/gtest.h>

#include "gui_test_util.hpp"
#include "vdt/core/error.hpp"

namespace vdt::gui {
namespace {

Program three_points(const Scene& scene, const RobotModel& robot) {
  Program p;
  p.robot_name = robot.name;
  p.tool_length = robot.dims.tool_length;
  p.scene = scene.json;
  for (int k = 0; k < 3; ++k) {
    Waypoint w;
    w.t = 1.0 + k;
    w.q = scene.initial_joints;
    w.q[0] += 0.2 * k;
    w.pose = tool_pose5(robot, w.q);
    w.opening = 0.06;
    p.waypoints.push_back(w);
  }
  return p;
}

TEST(ProgramReplay, PlaysStepsAndSeeks) {
  const Scene scene = load_scene(test::default_scene_path());
  const RobotModel robot = load_scene_robot(scene);
  ProgramReplay replay(three_points(scene, robot), scene, robot);
  EXPECT_EQ(replay.begin(), 1.0);
  EXPECT_EQ(replay.end(), 3.0);
  EXPECT_EQ(replay.time(), 1.0);
  EXPECT_EQ(replay.X_WO().size(), 2u);

  // Paused: nothing moves. Playing at 2x: 0.25 s of frames is 0.5 s of program.
  replay.advance(0.25);
  EXPECT_EQ(replay.time(), 1.0);
  replay.playing = true;
  replay.speed = 2.0;
  replay.advance(0.25);
  EXPECT_DOUBLE_EQ(replay.time(), 1.5);
  EXPECT_NEAR(replay.instant().q[0], scene.initial_joints[0] + 0.1, 1e-12);
  replay.advance(10);
  EXPECT_EQ(replay.time(), 3.0);
  EXPECT_FALSE(replay.playing);

  // Steps land on waypoints; seeking clamps.
  replay.seek(1.5);
  replay.step_forward();
  EXPECT_EQ(replay.time(), 2.0);
  replay.step_forward();
  EXPECT_EQ(replay.time(), 3.0);
  replay.step_forward();
  EXPECT_EQ(replay.time(), 3.0);
  replay.step_back();
  EXPECT_EQ(replay.time(), 2.0);
  replay.seek(2.5);
  replay.step_back();
  EXPECT_EQ(replay.time(), 2.0);
  replay.seek(-4);
  EXPECT_EQ(replay.time(), 1.0);
  replay.step_back();
  EXPECT_EQ(replay.time(), 1.0);

  Program empty = three_points(scene, robot);
  empty.waypoints.clear();
  EXPECT_THROW(ProgramReplay(empty, scene, robot), InputError);
}

}  // namespace
}  // namespace vdt::gui
