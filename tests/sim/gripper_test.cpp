// The gripper: GC closes until both fingers touch and attaches the part; GO
// releases it, it settles, and the fingers open fully.

#include "vdt/sim/gripper.hpp"

#include <gtest/gtest.h>

#include "support/scene_builder.hpp"
#include "vdt/core/units.hpp"

namespace vdt {
namespace {

TEST(Gripper, ClosesOnACubeAttachesItAndLetsItSettleOnRelease) {
  const RobotModel robot = load_robot_model("rv-m1");
  // The tool 15 mm above the table, pointing down, between the jaws a 20 mm cube.
  const Joints q = solve_ik(robot, Pose5{Vector3d(0.0, 0.3, 0.015), -kPi / 2, 0}, Joints{}).q;
  Json objects = Json::array({test::box_json("cube", {20, 20, 20}, {0, 300, 0}, true)});
  const Scene scene = test::build_scene(test::scene_json(q, objects));
  CollisionWorld world(robot, scene.objects);
  RobotFrames frames;
  frames.resize(robot);
  GripperState g;
  g.travel = {0.5 * robot.max_opening, 0.5 * robot.max_opening};
  pose_robot(robot, world, q, g, frames);
  EXPECT_EQ(close_gripper(robot, scene, world, q, g, {}, frames), 0);
  EXPECT_EQ(g.held, 0);
  EXPECT_NEAR(g.opening(), 0.020, 2 * kContactResolution);
  // Lifted 30 mm and released: it falls back to the table, the fingers open.
  const Joints up = solve_ik(robot, Pose5{Vector3d(0.0, 0.3, 0.045), -kPi / 2, 0}, q).q;
  pose_robot(robot, world, up, g, frames);
  EXPECT_NEAR(world.pose(world.object_body(0)).translation().z(), 0.030, 1e-6);
  const Release r = open_gripper(robot, scene, world, up, g, {}, frames);
  EXPECT_EQ(r.object, 0);
  EXPECT_NEAR(r.fall, 0.030, 2e-6);
  EXPECT_FALSE(r.guided);
  EXPECT_EQ(g.held, -1);
  EXPECT_DOUBLE_EQ(g.opening(), robot.max_opening);
  // Closing on nothing closes fully and attaches nothing.
  EXPECT_EQ(close_gripper(robot, scene, world, up, g, {}, frames), -1);
  EXPECT_NEAR(g.opening(), 0, 1e-12);
}

}  // namespace
}  // namespace vdt
