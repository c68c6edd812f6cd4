#include "vdt/world/collision.hpp"

#include <gtest/gtest.h>

#include <random>

#include "vdt/core/units.hpp"

namespace vdt {
namespace {

SceneObject box(const std::string& name, Vector3d size_mm, Vector3d pos_mm) {
  SceneObject o;
  o.name = name;
  o.shape = ObjectShape::Box;
  o.size = size_mm / 1000.0;
  o.X_WO = make_pose(pos_mm / 1000.0);
  return o;
}

SceneObject cylinder(const std::string& name, double r_mm, double l_mm, Vector3d pos_mm) {
  SceneObject o;
  o.name = name;
  o.shape = ObjectShape::Cylinder;
  o.radius = r_mm / 1000.0;
  o.length = l_mm / 1000.0;
  o.X_WO = make_pose(pos_mm / 1000.0);
  return o;
}

SceneObject block(Vector3d pos_mm) {
  SceneObject o;
  o.name = "block";
  o.shape = ObjectShape::BlockWithHole;
  o.size = Vector3d(0.08, 0.08, 0.12);
  o.hole_radius = 0.0145;
  o.hole_depth = 0.1;
  o.X_WO = make_pose(pos_mm / 1000.0);
  o.movable = false;
  return o;
}

class Collision : public ::testing::Test {
 protected:
  RobotModel robot = load_robot_model("rv-m1");
};

TEST_F(Collision, BoxesCollideSymmetricallyAndMeasureDistance) {
  CollisionWorld w(robot,
                   {box("a", {20, 20, 20}, {300, 0, 0}), box("b", {20, 20, 20}, {330, 0, 0})});
  const int a = w.object_body(0), b = w.object_body(1);
  EXPECT_FALSE(w.collide(a, b));
  EXPECT_NEAR(w.distance(a, b), 0.010, 1e-9);
  EXPECT_NEAR(w.distance(b, a), 0.010, 1e-9);
  w.set_pose(b, make_pose(Vector3d(0.315, 0, 0)));
  EXPECT_TRUE(w.collide(a, b));
  EXPECT_TRUE(w.collide(b, a));
  EXPECT_NEAR(w.penetration(a, b), 0.005, 1e-6);
  EXPECT_EQ(w.distance(a, b), 0.0);
}

TEST_F(Collision, TableClearanceOfTiltedShapes) {
  CollisionWorld w(robot,
                   {box("a", {20, 20, 20}, {300, 0, 0}), cylinder("c", 10, 40, {0, 300, 0})});
  EXPECT_NEAR(w.table_clearance(w.object_body(0)), 0, 1e-12);
  EXPECT_FALSE(w.collide(w.object_body(0), kTable));
  // Turn the box 45 deg about x about its centre: its lowest edge dips by 10(sqrt2 - 1) mm.
  w.set_pose(w.object_body(0),
             make_pose(Vector3d(0.3, 0, 0.01), rot_x(kPi / 4)) * make_pose(Vector3d(0, 0, -0.01)));
  EXPECT_NEAR(w.table_clearance(w.object_body(0)), -0.01 * (std::sqrt(2.0) - 1), 1e-12);
  EXPECT_TRUE(w.collide(w.object_body(0), kTable));
  // A cylinder lying on its side at height r touches the table.
  w.set_pose(w.object_body(1),
             make_pose(Vector3d(0, 0.3, 0.01), rot_x(kPi / 2)) * make_pose(Vector3d(0, 0, -0.02)));
  EXPECT_NEAR(w.table_clearance(w.object_body(1)), 0.0, 1e-12);
}

TEST_F(Collision, CylinderFitsCoaxiallyInTheHoleAndHitsItsWallOffAxis) {
  CollisionWorld w(robot, {block({0, 300, 0}), cylinder("shaft", 14, 30, {200, 200, 0})});
  const int shaft = w.object_body(1), blk = w.object_body(0);
  // Coaxial, at the bottom of the hole (20 mm floor): no collision, touching the floor.
  w.set_pose(shaft, make_pose(Vector3d(0, 0.3, 0.020 + 1e-6)));
  EXPECT_FALSE(w.collide(shaft, blk));
  EXPECT_NEAR(w.distance(shaft, blk), 1e-6, 1e-7);
  // 0.4 mm off the axis in any direction: still clear of the 0.5 mm clearance.
  for (int k = 0; k < 16; ++k) {
    const double a = 2 * kPi * k / 16;
    w.set_pose(shaft, make_pose(Vector3d(0.0004 * std::cos(a), 0.3 + 0.0004 * std::sin(a), 0.05)));
    EXPECT_FALSE(w.collide(shaft, blk)) << k;
    w.set_pose(shaft, make_pose(Vector3d(0.0007 * std::cos(a), 0.3 + 0.0007 * std::sin(a), 0.05)));
    EXPECT_TRUE(w.collide(shaft, blk)) << k;
  }
  // Fully inside the solid wall is a collision too (convex pieces, not a surface mesh).
  w.set_pose(shaft, make_pose(Vector3d(0.0, 0.3 + 0.0, 0.0)));
  EXPECT_TRUE(w.collide(shaft, blk));
  w.set_pose(shaft, make_pose(Vector3d(0.5, 0.3, 0.0)));
  EXPECT_FALSE(w.collide(shaft, blk));
}

TEST_F(Collision, QueriesAreSymmetricOnSeededRandomPoses) {
  CollisionWorld w(robot, {box("a", {30, 20, 25}, {0, 300, 0}), cylinder("c", 12, 30, {0, 330, 0}),
                           block({200, 200, 0})});
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> pos(-0.06, 0.06), ang(-kPi, kPi);
  for (int i = 0; i < 500; ++i) {
    const int a = w.object_body(static_cast<int>(rng() % 3));
    int b = w.object_body(static_cast<int>(rng() % 3));
    if (a == b)
      continue;
    w.set_pose(a, make_pose(w.pose(b).translation() + Vector3d(pos(rng), pos(rng), pos(rng)),
                            rpy_to_matrix(Vector3d(ang(rng), ang(rng), ang(rng)))));
    EXPECT_EQ(w.collide(a, b), w.collide(b, a));
    EXPECT_NEAR(w.distance(a, b), w.distance(b, a), 1e-6);
    // Broad phase agrees with the narrow phase: apart boxes never collide.
    if (!w.aabb(a).intersects(w.aabb(b))) {
      EXPECT_FALSE(w.collide(a, b));
    }
  }
}

TEST_F(Collision, RobotRulesFindTheTouchingLinkAndIgnoreTheBase) {
  CollisionWorld w(robot, {box("a", {30, 30, 30}, {0, 380, 0})});
  RobotCollisionRules rules(robot, w);
  RobotFrames frames;
  frames.resize(robot);
  // Zero pose: the fingers are 300 mm up, clear of the box, and the base stands on the table.
  forward_kinematics(robot, Joints{}, 0.03, frames);
  w.set_robot(frames);
  EXPECT_FALSE(rules.first_collision(w, -1).has_value());
  EXPECT_FALSE(rules.checks_table(0));
  EXPECT_TRUE(rules.checks_table(robot.hand_index));
  // Hand pointing down onto the box: the fingers hit it.
  const IkResult ik = solve_ik(robot, Pose5{Vector3d(0, 0.38, 0.02), -kPi / 2, 0}, Joints{});
  ASSERT_TRUE(ik.ok());
  // Open 60 mm the fingers straddle the 30 mm box; closed to 20 mm they hit it.
  forward_kinematics(robot, ik.q, 0.06, frames);
  w.set_robot(frames);
  EXPECT_FALSE(rules.first_collision(w, -1).has_value());
  forward_kinematics(robot, ik.q, 0.02, frames);
  w.set_robot(frames);
  const auto hit = rules.first_collision(w, -1);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->b, w.object_body(0));
  EXPECT_TRUE(hit->a == robot.finger_index[0] || hit->a == robot.finger_index[1]);
}

}  // namespace
}  // namespace vdt
