// The shared checks: one table of problem kinds used both ways; drops,
// floating parts and unmet goals in verify's schema.

#include "vdt/sim/checks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "support/scene_builder.hpp"
#include "vdt/robot/arm_model.hpp"

namespace vdt {
namespace {

TEST(Checks, ProblemKindsRoundTripThroughTheirNames) {
  for (ProblemKind k :
       {ProblemKind::JointLimit, ProblemKind::Unreachable, ProblemKind::Collision,
        ProblemKind::Dropped, ProblemKind::Floating, ProblemKind::Grasp, ProblemKind::GoalUnmet,
        ProblemKind::Slipped, ProblemKind::Tipped, ProblemKind::Unstable, ProblemKind::Jammed}) {
    ProblemKind back = ProblemKind::Collision;
    ASSERT_TRUE(problem_kind_from_string(to_string(k), &back)) << to_string(k);
    EXPECT_EQ(back, k);
  }
  ProblemKind k;
  EXPECT_FALSE(problem_kind_from_string("collided", &k));
  EXPECT_EQ(to_string(GoalType::OnTopOf), "on_top_of");
}

TEST(Checks, FloatingDroppedAndUnmetGoalsAreProblems) {
  const RobotModel robot = load_robot_model("rv-m1");
  Json objects = Json::array({test::box_json("a", {30, 30, 30}, {0, 300, 0}, true),
                              test::box_json("b", {20, 20, 20}, {100, 300, 0}, true)});
  const Scene scene = test::build_scene(
      test::scene_json(Joints{}, objects, Json::array({test::on_top_of_json("b", "a", 2)})));
  CollisionWorld world(robot, scene.objects);
  EXPECT_TRUE(floating_problems(scene, world, -1, 0, 0, kRestingTolerance).empty());
  // b lifted 10 mm: floating, and not on a.
  Isometry3d X = world.pose(world.object_body(1));
  X.translation().z() += 0.010;
  world.set_pose(world.object_body(1), X);
  const auto floating = floating_problems(scene, world, -1, 1.0, 3, kRestingTolerance);
  ASSERT_EQ(floating.size(), 1u);
  EXPECT_EQ(floating[0].parts[0], "b");
  EXPECT_EQ(problem_to_json(floating[0])["kind"], "floating");
  const auto unmet = unmet_goal_problems(check_goals(scene, world), 1.0, 3);
  ASSERT_EQ(unmet.size(), 1u);
  EXPECT_EQ(problem_to_json(unmet[0])["kind"], "goal_unmet");
  // A 10 mm fall outside a hole is a drop; 3 mm is not.
  Problem p;
  EXPECT_TRUE(dropped_problem(scene, Release{1, 0.010, false}, 0, 0, kDropTolerance, &p));
  EXPECT_EQ(p.kind, ProblemKind::Dropped);
  EXPECT_FALSE(dropped_problem(scene, Release{1, 0.003, false}, 0, 0, kDropTolerance, &p));
  EXPECT_FALSE(dropped_problem(scene, Release{1, 0.010, true}, 0, 0, kDropTolerance, &p));
}

// Issue 29: an "at" goal by yaw is judged modulo the part's symmetry.
TEST(Checks, AnAtGoalByYawIsMetModuloThePartsSymmetry) {
  const RobotModel robot = load_robot_model("rv-m1");
  Json objects = Json::array({test::box_json("cube", {30, 30, 30}, {0, 300, 0}, true, 100),
                              test::box_json("bar", {40, 20, 20}, {100, 300, 0}, true, 100)});
  const auto at = [](const std::string& object, double x_mm, double yaw_deg) {
    return Json{{"type", "at"},
                {"object", object},
                {"position", {x_mm, 300, 0}},
                {"yaw", yaw_deg},
                {"tolerance", 1}};
  };
  const auto met = [&](const Json& goal) {
    const Scene scene = test::build_scene(test::scene_json(Joints{}, objects, Json::array({goal})));
    CollisionWorld world(robot, scene.objects);
    return check_goals(scene, world).front().met;
  };
  // The square cube turned 100 deg is at 10 deg (mod 90), within 5 deg of 13 but not of 20.
  EXPECT_TRUE(met(at("cube", 0, 13)));
  EXPECT_TRUE(met(at("cube", 0, -77)));
  EXPECT_FALSE(met(at("cube", 0, 20)));
  // The bar (180 deg symmetry) turned 100 deg is not at 10 deg, but is at 280.
  EXPECT_FALSE(met(at("bar", 100, 10)));
  EXPECT_TRUE(met(at("bar", 100, 282)));
  // Position: 2 mm off with a 1 mm tolerance is not met.
  EXPECT_FALSE(met(at("cube", 2, 10)));
}

TEST(Checks, ASelfCollisionIsACollisionProblemNamingBothLinks) {
  // The UR5's upper arm straight up, the forearm folded down into the shoulder.
  const RobotModel robot = load_arm_model(
      std::string(VDT_TEST_DATA_DIR) + "/robots/ur5_description/urdf/ur5.urdf", {"tool0", {}});
  CollisionWorld world(robot, {});
  RobotFrames frames;
  frames.resize(robot);
  forward_kinematics(robot, Joints{0.0, -M_PI / 2, 3.1, 0.0, 0.0, 0.0}, robot.max_opening, frames);
  world.set_robot(frames);
  const RobotCollisionRules rules(robot, world);
  CollisionTracker tracker;
  std::vector<Problem> problems;
  tracker.check(world, rules, -1, kPenetrationTolerance, 1.5, 2, problems);
  const auto it = std::find_if(problems.begin(), problems.end(), [](const Problem& p) {
    return p.parts == std::vector<std::string>{"forearm_link", "shoulder_link"};
  });
  ASSERT_NE(it, problems.end());
  EXPECT_EQ(it->kind, ProblemKind::Collision);
  EXPECT_GT(it->value, 0.01);
  EXPECT_EQ(it->message.rfind("forearm_link penetrates shoulder_link by up to ", 0), 0u)
      << it->message;
}

}  // namespace
}  // namespace vdt
