#include "vdt/verify/verify.hpp"

#include <gtest/gtest.h>

#include "support/scene_builder.hpp"
#include "support/temp_dir.hpp"
#include "support/test_arms.hpp"
#include "support/trace_builder.hpp"
#include "vdt/core/units.hpp"
#include "vdt/movemaster/export.hpp"
#include "vdt/movemaster/import.hpp"
#include "vdt/program/refine.hpp"
#include "vdt/teach/session.hpp"

namespace vdt {
namespace {

constexpr double kDown = -kPi / 2;

// The jaws' check step is the robot's: the RV-M1's 40 mm/s gives the step
// teaching and verification always used (half of it over a 120 Hz period);
// an arm whose hand is twice as fast steps twice as far; an explicit grip
// speed overrides either.
TEST(VerifyGripper, TheCheckStepFollowsTheRobotsFingerSpeed) {
  const RobotModel rv_m1 = load_robot_model("rv-m1");
  EXPECT_EQ(verify_gripper_options(rv_m1, {}).finger_step, 0.5 * 0.040 / 120.0);
  EXPECT_EQ(finger_step(rv_m1), 0.5 * 0.040 / 120.0);
  const test::TempDir dir("verify-grip-speed");
  const RobotModel fast = test::load_ur5_with_gripper_speed(dir.path(), 80);
  EXPECT_DOUBLE_EQ(fast.finger_speed, 0.080);
  EXPECT_DOUBLE_EQ(verify_gripper_options(fast, {}).finger_step,
                   2 * verify_gripper_options(rv_m1, {}).finger_step);
  VerifyOptions slow;
  slow.grip_speed = 0.020;
  EXPECT_DOUBLE_EQ(verify_gripper_options(fast, slow).finger_step, finger_step_at(0.020));
}

class Verify : public ::testing::Test {
 protected:
  void SetUp() override {
    robot = load_robot_model("rv-m1");
    q0 = ik(Vector3d(0.25, 0.25, 0.12));
    scene_json =
        test::scene_json(q0, test::pick_and_place_cubes_json(), test::pick_and_place_goal_json());
    scene = parse_scene(scene_json, "verify-scene.json");
  }

  Joints ik(const Vector3d& p, double pitch = kDown) const {
    const IkResult r = solve_ik(robot, Pose5{p, pitch, 0}, Joints{});
    EXPECT_TRUE(r.ok()) << r.message(robot);
    return r.q;
  }

  // A hand-made program through the given tool positions (pointing down).
  Program program_through(const std::vector<Vector3d>& points) const {
    Program p;
    p.robot_name = robot.name;
    p.tool_length = robot.dims.tool_length;
    p.scene = scene_json;
    double t = 0;
    for (const Vector3d& x : points) {
      Waypoint w;
      w.t = t += 1.0;
      w.q = ik(x);
      w.pose = tool_pose5(robot, w.q);
      w.opening = robot.max_opening;
      p.waypoints.push_back(w);
    }
    return p;
  }

  void event(Program& p, int waypoint, GripperAction action, const std::string& object) const {
    p.events.push_back({p.waypoints[waypoint].t, waypoint, action, object});
  }

  // object2 picked at (250, 250) mm and set on object1 at (300, 200) mm, the
  // release 1 mm above its top.
  Program pick_and_place_program() const {
    Program p = program_through({{0.25, 0.25, 0.12},
                                 {0.25, 0.25, 0.005},
                                 {0.25, 0.25, 0.1},
                                 {0.30, 0.20, 0.1},
                                 {0.30, 0.20, 0.036},
                                 {0.30, 0.20, 0.12}});
    event(p, 1, GripperAction::Close, "object2");
    event(p, 4, GripperAction::Open, "object2");
    return p;
  }

  RobotModel robot;
  Joints q0{};
  Json scene_json;
  Scene scene;
};

TEST_F(Verify, AGoodPickAndPlacePasses) {
  const Program p = pick_and_place_program();
  const VerifyReport r = verify_program(p, scene, robot);
  EXPECT_TRUE(r.ok()) << report_to_json(r, scene).dump(2);
  ASSERT_EQ(r.goals.size(), 1u);
  EXPECT_TRUE(r.goals[0].met);
  EXPECT_LT(r.goals[0].error, 1e-6);
  EXPECT_NEAR(r.final_object_poses[1].translation().z(), 0.030, 2e-6);
  // Steps of at most 1 mm: at least one check per millimetre of the tool's travel.
  double travel = 0;
  for (size_t i = 1; i < p.waypoints.size(); ++i)
    travel += (p.waypoints[i].pose.p_WT - p.waypoints[i - 1].pose.p_WT).norm();
  EXPECT_GE(r.configurations_checked, static_cast<long>(travel / 0.001));
}

// Issue 15: the RV-M1's coupled jaws centre a part grasped off-centre, so a
// pick 4 mm beside object2 still sets it centred on object1 (the old
// independent fingers left it 4 mm off: goal unmet); the MOVEMASTER export,
// imported again, verifies to the same end.
TEST_F(Verify, CoupledJawsCentreAnOffCentrePartAndTheExportAgrees) {
  RobotFrames frames;
  frames.resize(robot);
  forward_kinematics(robot, ik(Vector3d(0.25, 0.25, 0.005)), robot.max_opening, frames);
  const Vector3d jaw_W = frames.X_WT.linear().col(1);
  const Vector3d p_mm = Vector3d(250, 250, 0) + 4 * jaw_W;
  scene_json["objects"][1]["position"] = {p_mm.x(), p_mm.y(), 0};
  scene_json["objects"][1]["rpy"] = {0, 0, rad_to_deg(std::atan2(jaw_W.y(), jaw_W.x()))};
  scene = parse_scene(scene_json, "verify-scene.json");
  const Program p = pick_and_place_program();
  const VerifyReport r = verify_program(p, scene, robot);
  EXPECT_TRUE(r.ok()) << report_to_json(r, scene).dump(2);
  ASSERT_EQ(r.goals.size(), 1u);
  EXPECT_LT(r.goals[0].error, 1e-5);
  const Vector3d end = r.final_object_poses[1].translation();
  EXPECT_NEAR((end - Vector3d(0.30, 0.20, 0.030)).norm(), 0.0, 1e-5);

  // Export, import, verify: the same end within the export's rounding (0.1 mm).
  const ExportResult exported = export_program(p, robot);
  ASSERT_TRUE(exported.ok()) << exported.failure;
  ImportOptions io;
  io.scene = scene_json;
  const Program back = import_movemaster(exported.text, "exported.txt", io);
  const VerifyReport rb = verify_program(back, scene, robot);
  EXPECT_TRUE(rb.ok()) << report_to_json(rb, scene).dump(2);
  EXPECT_LT((rb.final_object_poses[1].translation() - end).norm(), 2e-4);
}

TEST_F(Verify, ACollisionIsReportedWithPartsAndDepth) {
  // Pick object2, then carry it low through object1.
  // (3 mm above the table: joint interpolation sags a little below the chord.)
  Program p = program_through(
      {{0.25, 0.25, 0.12}, {0.25, 0.25, 0.005}, {0.25, 0.25, 0.008}, {0.30, 0.20, 0.008}});
  event(p, 1, GripperAction::Close, "object2");
  const VerifyReport r = verify_program(p, scene, robot);
  ASSERT_FALSE(r.ok());
  ASSERT_FALSE(r.problems.empty());
  // The held part's collision (the fingers around it meet object1 too).
  auto it = std::find_if(r.problems.begin(), r.problems.end(),
                         [](const VerifyProblem& pr) { return pr.parts[0] == "object2"; });
  ASSERT_NE(it, r.problems.end());
  const VerifyProblem& c = *it;
  EXPECT_EQ(c.kind, ProblemKind::Collision);
  EXPECT_EQ(c.waypoint, 3);
  EXPECT_EQ(c.parts[0], "object2");
  EXPECT_EQ(c.parts[1], "object1");
  EXPECT_GT(c.value, 0.005);  // the deepest overlap along the way
  EXPECT_NE(c.message.find("object2 penetrates object1"), std::string::npos);
  // A lasting collision is one problem, not one per step.
  int collisions = 0;
  for (const auto& pr : r.problems)
    collisions +=
        pr.kind == ProblemKind::Collision && pr.parts[0] == "object2" && pr.parts[1] == "object1";
  EXPECT_EQ(collisions, 1);
}

TEST_F(Verify, FingersIntoTheTableAreACollision) {
  Program p = program_through({{0.25, 0.25, 0.12}, {0.20, 0.30, 0.05}, {0.20, 0.30, -0.005}});
  const VerifyReport r = verify_program(p, scene, robot);
  ASSERT_FALSE(r.ok());
  ASSERT_FALSE(r.problems.empty());
  EXPECT_EQ(r.problems.front().parts[1], "table");
  EXPECT_NEAR(r.problems.front().value, 0.005, 1e-4);
}

TEST_F(Verify, AJointPastItsRangeIsReported) {
  Program p = program_through({{0.25, 0.25, 0.12}});
  Waypoint w = p.waypoints[0];
  w.t = 2;
  w.q[3] = deg_to_rad(95);  // J4 past +90
  w.pose = tool_pose5(robot, w.q);
  p.waypoints.push_back(w);
  const VerifyReport r = verify_program(p, scene, robot);
  bool found = false;
  for (const auto& pr : r.problems)
    if (pr.kind == ProblemKind::JointLimit) {
      found = true;
      EXPECT_EQ(pr.parts[0], "J4");
      EXPECT_NEAR(pr.value, 0, deg_to_rad(0.6));  // caught within one 0.5 deg step
    }
  EXPECT_TRUE(found);
}

TEST_F(Verify, AReleaseHighAboveItsSupportIsADrop) {
  Program p = program_through({{0.25, 0.25, 0.12}, {0.25, 0.25, 0.005}, {0.30, 0.20, 0.1}});
  event(p, 1, GripperAction::Close, "object2");
  event(p, 2, GripperAction::Open, "object2");
  const VerifyReport r = verify_program(p, scene, robot);
  ASSERT_FALSE(r.ok());
  bool dropped = false;
  for (const auto& pr : r.problems)
    if (pr.kind == ProblemKind::Dropped) {
      dropped = true;
      EXPECT_NEAR(pr.value, 0.1 - 0.005 - 0.030, 1e-4);  // from 65 mm down onto object1's top
    }
  EXPECT_TRUE(dropped);
  // It still landed on object1, so the goal itself is met.
  EXPECT_TRUE(r.goals[0].met) << r.goals[0].detail;
}

TEST_F(Verify, AGraspOfNothingAndAnUnmetGoalFail) {
  // Closes 40 mm beside object2 (out of the fingers' reach: at 30 mm a finger
  // met its corner and the coupled jaws pushed it in and held it), then never
  // places anything.
  Program p = program_through({{0.25, 0.25, 0.12}, {0.25, 0.29, 0.005}, {0.25, 0.29, 0.1}});
  event(p, 1, GripperAction::Close, "object2");
  const VerifyReport r = verify_program(p, scene, robot);
  ASSERT_FALSE(r.ok());
  bool grasp = false;
  for (const auto& pr : r.problems)
    grasp = grasp || pr.kind == ProblemKind::Grasp;
  EXPECT_TRUE(grasp);
  EXPECT_FALSE(r.goals[0].met);
  EXPECT_GT(r.goals[0].error, 0.05);
}

TEST_F(Verify, ReplayingWhatTeachingRecordedReproducesItsFinalPoses) {
  TeachSession session(robot, scene);
  test::TraceBuilder trace =
      test::pick_object2_and_release_over_object1(robot, session.state().q, 0.037);
  trace.move_to(Vector3d(0.30, 0.20, 0.12), kDown, 0, 1.0, 1.0);
  for (const auto& s : trace.samples())
    session.step(s);
  const VerifyReport r = verify_program(session.program(), scene, robot);
  EXPECT_TRUE(r.ok()) << report_to_json(r, scene).dump(2);
  for (size_t i = 0; i < scene.objects.size(); ++i)
    EXPECT_LT((r.final_object_poses[i].translation() -
               session.object_pose(static_cast<int>(i)).translation())
                  .norm(),
              1e-4);
}

TEST_F(Verify, RefinementKeepsAPointWhoseShortcutWouldCollide) {
  // Over a wall and down the other side; a huge tolerance would cut the corner.
  Json j = scene_json;
  j["objects"].push_back({{"name", "wall"},
                          {"shape", "box"},
                          {"size", {80, 10, 60}},
                          {"position", {150, 300, 0}},
                          {"movable", false}});
  const Scene s = parse_scene(j, "wall.json");
  Program p = program_through(
      {{0.15, 0.25, 0.03}, {0.15, 0.25, 0.16}, {0.15, 0.35, 0.16}, {0.15, 0.35, 0.03}});
  p.scene = j;
  RefineOptions options;
  options.tolerance_m = 0.5;
  options.tolerance_rad = kPi;
  EXPECT_EQ(refine_program(p, options, joint_range_check(robot)).points_after, 2);
  const RefineResult r = refine_program(p, options, replay_shortcut_check(p, s, robot));
  EXPECT_EQ(r.points_after, 3);  // one corner stays; the diagonal from it clears the wall
  const VerifyReport v = verify_program(r.program, s, robot);
  EXPECT_TRUE(v.problems.empty()) << report_to_json(v, s).dump(2);  // (its goal is another matter)
}

TEST_F(Verify, TouchingAndInsideGoals) {
  Json j = scene_json;
  j["objects"] = {
      {{"name", "pole"}, {"shape", "box"}, {"size", {20, 20, 40}}, {"position", {200, 245, 0}}},
      {{"name", "plate"},
       {"shape", "box"},
       {"size", {100, 10, 30}},
       {"position", {200, 260, 0}},
       {"movable", false}},
      test::cylinder_json("shaft", 14, 30, {0, 300, 20}, true),
      test::block_with_hole_json("block", {80, 80, 120}, 14.5, 100, {0, 300, 0}, false)};
  j["goals"] = {{{"type", "touching"}, {"object", "pole"}, {"with", {"plate"}}, {"tolerance", 0.1}},
                {{"type", "inside"}, {"object", "shaft"}, {"hole", "block"}, {"tolerance", 0.1}}};
  const Scene s = parse_scene(j, "goals.json");
  CollisionWorld world(robot, s.objects);
  auto goals = check_goals(s, world);
  ASSERT_EQ(goals.size(), 2u);
  EXPECT_TRUE(goals[0].met) << goals[0].detail;  // pole face at 255 against the plate's at 255
  EXPECT_TRUE(goals[1].met) << goals[1].detail;
  // 1 mm apart / 0.3 mm off the axis: not met, with the measured error.
  world.set_pose(world.object_body(0), make_pose(Vector3d(0.2, 0.244, 0)));
  world.set_pose(world.object_body(2), make_pose(Vector3d(0.0003, 0.3, 0.02)));
  goals = check_goals(s, world);
  EXPECT_FALSE(goals[0].met);
  EXPECT_NEAR(goals[0].error, 0.001, 1e-6);
  EXPECT_FALSE(goals[1].met);
  EXPECT_NEAR(goals[1].error, 0.0003, 1e-9);
}

}  // namespace
}  // namespace vdt
