#include "vdt/teach/session.hpp"

#include <gtest/gtest.h>

#include "support/scene_builder.hpp"
#include "support/temp_dir.hpp"
#include "support/test_arms.hpp"
#include "support/trace_builder.hpp"
#include "vdt/core/units.hpp"

namespace vdt {
namespace {

using test::TraceBuilder;

constexpr double kMm = 1e-3;
constexpr double kDown = -kPi / 2;

// A scene with the given objects; the robot starts with its TCP at `start` [m]
// pointing straight down.
Json scene_json(const Json& objects, const Vector3d& start = Vector3d(0.25, 0.25, 0.12)) {
  return test::scene_json_pointing_down_at(start, objects);
}

// A movable cube of side `size` [mm], its bottom centre at (x, y, z) [mm].
Json cube(const std::string& name, double size, double x, double y, double z = 0) {
  return test::box_json(name, {size, size, size}, {x, y, z}, true);
}

// The fingers are shown moving at the robot's speed unless told otherwise:
// the RV-M1's 40 mm/s, a UR5 whose side file says 80 mm/s at that.
TEST(SessionGripSpeed, IsTheRobotsUnlessGiven) {
  const RobotModel rv_m1 = load_robot_model("rv-m1");
  const Scene rv_m1_scene = parse_scene(scene_json(Json::array()), "test-scene.json");
  EXPECT_EQ(TeachSession(rv_m1, rv_m1_scene, {}).options().grip_speed, 0.040);
  const test::TempDir dir("session-grip-speed");
  const RobotModel fast = test::load_ur5_with_gripper_speed(dir.path(), 80);
  Scene scene;
  scene.initial_joints = fast.home;
  EXPECT_DOUBLE_EQ(TeachSession(fast, scene, {}).options().grip_speed, 0.080);
  TeachOptions given;
  given.grip_speed = 0.010;
  EXPECT_EQ(TeachSession(fast, scene, given).options().grip_speed, 0.010);
}

class Session : public ::testing::Test {
 protected:
  std::unique_ptr<TeachSession> make(const Json& scene, TeachOptions options = {}) {
    Scene s = parse_scene(scene, "test-scene.json");
    RobotModel robot = load_scene_robot(s);  // before s is moved from
    return std::make_unique<TeachSession>(std::move(robot), std::move(s), options);
  }
  static void run(TeachSession& session, const TraceBuilder& trace) {
    for (const auto& sample : trace.samples())
      session.step(sample);
  }
};

TEST_F(Session, BindsOnGraspWithoutAJumpAndFollowsThePalm) {
  auto session = make(scene_json(Json::array()));
  const Joints q0 = session->state().q;
  const Isometry3d X0 = session->frames().X_WT;
  TraceBuilder trace(session->robot(), q0);
  trace.hold(0.1, 0.0);
  run(*session, trace);
  EXPECT_FALSE(session->state().bound);
  // Grasp: bound, and the arm has not moved.
  TraceBuilder t2 = trace;
  t2.hold(0.05, 1.0);
  for (size_t i = trace.samples().size(); i < t2.samples().size(); ++i)
    session->step(t2.samples()[i]);
  EXPECT_TRUE(session->state().bound);
  EXPECT_EQ(session->counters().bindings, 1);
  EXPECT_LT((session->frames().X_WT.translation() - X0.translation()).norm(), 1e-12);
  // X_PT as the issue defines it.
  const Isometry3d X_PT = session->state().X_WP.inverse() * X0;
  EXPECT_LT((session->state().X_PT.matrix() - X_PT.matrix()).norm(), 1e-12);
  // Moving the palm 20 mm along +x moves the TCP 20 mm along +x.
  const size_t before = t2.samples().size();
  t2.move_to(make_pose(X0.translation() + Vector3d(0.02, 0, 0), X0.linear()), 0.5, 1.0);
  for (size_t i = before; i < t2.samples().size(); ++i)
    session->step(t2.samples()[i]);
  EXPECT_LT(
      (session->frames().X_WT.translation() - (X0.translation() + Vector3d(0.02, 0, 0))).norm(),
      1e-9);
  EXPECT_GT(session->counters().waypoints, 50);
}

TEST_F(Session, NoBindingWhenThePalmIsAway) {
  auto session = make(scene_json(Json::array()));
  hand::HandSample s;
  s.t = 0.01;
  s.X_WP = make_pose(Vector3d(-0.3, 0.1, 0.2));
  s.flex_count = 5;
  s.flex.fill(1.0);
  session->step(s);
  EXPECT_EQ(session->state().gesture, hand::Gesture::Grasp);
  EXPECT_FALSE(session->state().bound);
}

TEST_F(Session, HoldsTheLastValidPoseOnAnUnreachableGoalAndUnbindsOnOpen) {
  auto session = make(scene_json(Json::array()));
  TraceBuilder trace(session->robot(), session->state().q);
  trace.hold(0.05, 1.0).move_to(Vector3d(0.25, 0.25, 0.12), kDown, 0, 0.1, 1.0);
  run(*session, trace);
  const Joints q_before = session->state().q;
  // 700 mm out: out of reach; the arm holds.
  TraceBuilder far = trace;
  far.move_to(Vector3d(0.5, 0.5, 0.12), kDown, 0, 0.2, 1.0);
  for (size_t i = trace.samples().size(); i < far.samples().size(); ++i)
    session->step(far.samples()[i]);
  EXPECT_GT(session->counters().out_of_reach, 0);
  // It followed the goal as far as it could reach, then held still.
  const Joints q_held = session->state().q;
  EXPECT_NE(q_held, q_before);
  EXPECT_EQ(session->state().last_reject, RejectReason::OutOfReach);
  EXPECT_NE(session->state().last_reject_message.find("out of reach"), std::string::npos);
  // Open the hand: unbound; moving the palm moves nothing.
  TraceBuilder open = far;
  open.hold(0.05, 0.0).move_to(Vector3d(0.2, 0.2, 0.1), kDown, 0, 0.2, 0.0);
  for (size_t i = far.samples().size(); i < open.samples().size(); ++i)
    session->step(open.samples()[i]);
  EXPECT_FALSE(session->state().bound);
  EXPECT_EQ(session->state().q, q_held);
}

TEST_F(Session, GripperStopsOnABoxAndOnACylinder) {
  for (const Json& object : {Json{{"name", "cube"},
                                  {"shape", "box"},
                                  {"size", {20, 20, 20}},
                                  {"position", {250, 250, 0}},
                                  {"rpy", {0, 0, 45}}},
                             Json{{"name", "cyl"},
                                  {"shape", "cylinder"},
                                  {"radius", 12},
                                  {"length", 30},
                                  {"position", {250, 250, 0}}}}) {
    auto session = make(scene_json(Json::array({object})));
    TraceBuilder trace(session->robot(), session->state().q);
    trace.hold(0.05, 1.0)
        .move_to(Vector3d(0.25, 0.25, 0.005), kDown, 0, 1.0, 1.0)
        .key(true, 1.0)
        .hold(1.5, 1.0);
    run(*session, trace);
    const GripperState& g = session->state().gripper;
    const double half = object["shape"] == "box" ? 0.010 : 0.012;
    // (The arm faces 45 deg here, so the cube is turned 45 deg to meet the fingers square.)
    EXPECT_NEAR(g.travel[0], half, 2e-5) << object["name"];
    EXPECT_NEAR(g.travel[1], half, 2e-5) << object["name"];
    EXPECT_EQ(g.held, 0);
    EXPECT_EQ(session->counters().grasps, 1);
    ASSERT_EQ(session->program().events.size(), 1u);
    EXPECT_EQ(session->program().events[0].action, GripperAction::Close);
    EXPECT_EQ(session->program().events[0].object, object["name"].get<std::string>());
  }
}

TEST_F(Session, ClosingOnNothingAttachesNothing) {
  auto session = make(scene_json(Json::array({cube("cube", 20, 300, 300)})));
  TraceBuilder trace(session->robot(), session->state().q);
  trace.key(true, 0.0).hold(2.0, 0.0);
  run(*session, trace);
  EXPECT_NEAR(session->state().gripper.opening(), 0.0, 1e-12);
  EXPECT_EQ(session->state().gripper.held, -1);
  ASSERT_EQ(session->program().events.size(), 1u);
  EXPECT_EQ(session->program().events[0].object, "");
}

// Pick object2 from (250, 250) and place it on object1 at (300, 200).
TraceBuilder pick_and_place(const TeachSession& session, double place_z_above = 0.001) {
  return test::pick_object2_and_place_on_object1(session.robot(), session.state().q,
                                                 0.030 + 0.005 + place_z_above);
}

TEST_F(Session, PickCarryReleaseAndSettleOnAnotherObject) {
  auto session = make(scene_json(test::pick_and_place_cubes_json()));
  run(*session, pick_and_place(*session, 0.003));
  const Isometry3d X = session->object_pose(1);
  EXPECT_NEAR(X.translation().z(), 0.030, 2e-6);  // resting on object1's top face
  EXPECT_LT((X.translation().head<2>() - Eigen::Vector2d(0.30, 0.20)).norm(), 1e-3);
  EXPECT_EQ(session->counters().grasps, 1);
  EXPECT_EQ(session->state().gripper.held, -1);
  ASSERT_EQ(session->program().events.size(), 2u);
  EXPECT_EQ(session->program().events[1].action, GripperAction::Open);
  EXPECT_EQ(session->program().events[1].object, "object2");
  // While carried, the waypoints say what is held.
  int held = 0;
  for (const Waypoint& w : session->program().waypoints)
    held += w.held == "object2";
  EXPECT_GT(held, 100);
  // object1 never moved.
  EXPECT_LT((session->object_pose(0).translation() - Vector3d(0.3, 0.2, 0)).norm(), 1e-12);
}

TEST_F(Session, TheSameTraceGivesTheSameResult) {
  const Json scene = scene_json(test::pick_and_place_cubes_json());
  auto a = make(scene), b = make(scene);
  const TraceBuilder trace = pick_and_place(*a);
  run(*a, trace);
  run(*b, trace);
  EXPECT_EQ(a->object_pose(1).matrix(), b->object_pose(1).matrix());
  ASSERT_EQ(a->program().waypoints.size(), b->program().waypoints.size());
  for (size_t i = 0; i < a->program().waypoints.size(); ++i)
    EXPECT_EQ(a->program().waypoints[i].q, b->program().waypoints[i].q);
}

TEST_F(Session, AHeldPartCannotPassThroughAnObjectAndSlidesAlongIt) {
  // Carry the cube towards a wall that stands in the way, then along it.
  Json objects = {cube("object2", 20, 150, 250),
                  {{"name", "wall"},
                   {"shape", "box"},
                   {"size", {10, 120, 18}},
                   {"position", {200, 250, 0}},
                   {"movable", false}}};
  auto session = make(scene_json(objects, Vector3d(0.15, 0.25, 0.12)));
  TraceBuilder trace(session->robot(), session->state().q);
  trace.hold(0.05, 1.0)
      .move_to(Vector3d(0.15, 0.25, 0.005), kDown, 0, 1.0, 1.0)
      .key(true, 1.0)
      .hold(1.2, 1.0)
      .move_to(Vector3d(0.15, 0.25, 0.02), kDown, 0, 0.3, 1.0)
      // 40 mm past the wall's face (x = 195 mm) and 20 mm along it.
      .move_to(Vector3d(0.22, 0.27, 0.02), kDown, 0, 1.0, 1.0);
  run(*session, trace);
  EXPECT_GT(session->counters().contact, 0);
  CollisionWorld& world = const_cast<CollisionWorld&>(session->world());
  const int cube = world.object_body(0), wall = world.object_body(1);
  EXPECT_FALSE(world.collide(cube, wall));
  EXPECT_LT(world.distance(cube, wall), 5e-5);  // held against the wall's face
  // It stayed on the near side, however far past the wall the hand went.
  EXPECT_LT(session->object_pose(0).translation().x(), 0.195);
  // It slid along the face towards the goal's y.
  EXPECT_GT(session->object_pose(0).translation().y(), 0.265);
}

TEST_F(Session, AHeldBoxPushedIntoACornerEndsTouchingBothPlates) {
  // Two plates standing at right angles form a corner; the pole is pushed past it.
  Json objects = {
      {{"name", "object6"}, {"shape", "box"}, {"size", {20, 20, 80}}, {"position", {120, 220, 0}}},
      {{"name", "object4"},
       {"shape", "box"},
       {"size", {100, 10, 30}},
       {"position", {180, 290, 0}},
       {"movable", false}},
      {{"name", "object5"},
       {"shape", "box"},
       {"size", {10, 100, 30}},
       {"position", {235, 235, 0}},
       {"movable", false}}};
  auto session = make(scene_json(objects, Vector3d(0.12, 0.22, 0.12)));
  TraceBuilder trace(session->robot(), session->state().q);
  trace.hold(0.05, 1.0)
      .move_to(Vector3d(0.12, 0.22, 0.040), kDown, 0, 1.0, 1.0)
      .key(true, 1.0)
      .hold(1.2, 1.0)
      .move_to(Vector3d(0.12, 0.22, 0.045), kDown, 0, 0.3, 1.0)
      // Aim 5 mm beyond the corner on both axes (the corner for the pole's centre is (220, 275)).
      .move_to(Vector3d(0.225, 0.280, 0.045), kDown, 0, 2.0, 1.0)
      .hold(0.5, 1.0);
  run(*session, trace);
  CollisionWorld& world = const_cast<CollisionWorld&>(session->world());
  const int pole = world.object_body(0);
  EXPECT_LT(world.distance(pole, world.object_body(1)), 5e-5);
  EXPECT_LT(world.distance(pole, world.object_body(2)), 5e-5);
  EXPECT_FALSE(world.collide(pole, world.object_body(1)));
  EXPECT_FALSE(world.collide(pole, world.object_body(2)));
}

TEST_F(Session, ShortDropoutsKeepTheBindingLongOnesReleaseIt) {
  auto session = make(scene_json(Json::array()));
  TraceBuilder trace(session->robot(), session->state().q);
  trace.hold(0.05, 1.0).dropout(0.2).hold(0.05, 1.0);
  run(*session, trace);
  EXPECT_TRUE(session->state().bound);
  EXPECT_EQ(session->counters().bindings, 1);
  EXPECT_GT(session->counters().dropouts, 20);
  TraceBuilder t2 = trace;
  t2.dropout(0.8);
  for (size_t i = trace.samples().size(); i < t2.samples().size(); ++i)
    session->step(t2.samples()[i]);
  EXPECT_FALSE(session->state().bound);
}

TEST_F(Session, ScenesOverlappingAtTheStartAreRefused) {
  try {
    make(scene_json({cube("a", 30, 300, 200), cube("b", 30, 310, 210)}));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(
        std::string(e.what()).rfind("test-scene.json: objects[1]: \"b\" overlaps \"a\" by", 0), 0u)
        << e.what();
  }
  try {
    make(scene_json(Json::array({cube("low", 30, 300, 200, -5)})));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "test-scene.json: objects[0]: \"low\" reaches 5.000 mm below the table (z = 0)");
  }
}

TEST_F(Session, AGapInTheSamplesRestartsTheFilter) {
  TeachOptions options;
  options.filter = true;
  auto session = make(scene_json(Json::array()), options);
  hand::HandSample s;
  s.flex_count = 5;
  s.X_WP = make_pose(Vector3d(0.2, 0, 0.1));
  for (int i = 0; i < 10; ++i, s.t += 0.01)
    session->step(s);
  // A jump after a short gap is smoothed; after a gap over 0.25 s it is taken as is.
  s.X_WP.translation().x() = 0.3;
  session->step(s);
  EXPECT_LT(session->state().X_WP.translation().x(), 0.29);
  s.t += options.filter_reset_gap + 0.01;
  s.X_WP.translation().x() = 0.35;
  session->step(s);
  EXPECT_DOUBLE_EQ(session->state().X_WP.translation().x(), 0.35);
}

}  // namespace
}  // namespace vdt
