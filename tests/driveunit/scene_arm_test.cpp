#include "vdt/driveunit/scene_arm.hpp"

#include <gtest/gtest.h>

namespace vdt {
namespace {

Scene scene_with_box(double x_mm, double y_mm) {
  return parse_scene(Json{{"format", "vdt-scene"},
                          {"version", 2},
                          {"units", {{"length", "mm"}, {"angle", "deg"}}},
                          {"objects",
                           {{{"name", "box"},
                             {"shape", "box"},
                             {"size", {60, 60, 400}},
                             {"position", {x_mm, y_mm, 0}}}}}},
                     "box.json");
}

// Turning J1 by +90 deg sweeps the arm from +Y to +X: a box at (+450, 0) is
// hit, one at (-450, 0) is not.
TEST(SceneArm, MovesAreCheckedForCollisions) {
  const RobotModel robot = load_robot_model("rv-m1");
  UnitMove m;
  m.to = {deg_to_rad(90), 0, 0, 0, 0};
  m.duration = 1;
  {
    SceneArm arm(robot, scene_with_box(450, 0));
    const std::string why = arm.move(m);
    EXPECT_NE(why.find("collides with box"), std::string::npos) << why;
    EXPECT_LT(arm.joints()[0], deg_to_rad(90));  // stopped before the box
    EXPECT_EQ(arm.moves(), 0);
  }
  {
    std::vector<double> times;
    SceneArm arm(robot, scene_with_box(-450, 0), {},
                 [&](const Joints&, double t) { times.push_back(t); });
    EXPECT_EQ(arm.move(m), "");
    EXPECT_EQ(arm.joints()[0], deg_to_rad(90));
    EXPECT_EQ(arm.moves(), 1);
    EXPECT_NEAR(arm.time(), 1.0, 1e-12);
    ASSERT_FALSE(times.empty());
    EXPECT_NEAR(times.back(), 1.0, 1e-12);
    arm.dwell(0.5);
    arm.grip(true, 0.3, false);
    EXPECT_NEAR(arm.time(), 1.8, 1e-12);
    EXPECT_TRUE(arm.closed());
  }
}

}  // namespace
}  // namespace vdt
