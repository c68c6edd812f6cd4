// The URDF written for other tools, read back with urdfdom's parser.

#include "vdt/robot/urdf.hpp"

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

namespace vdt {
namespace {

// Links, joints, ranges, axes and shapes as the robot description has them.
void expect_urdf_matches(const RobotModel& robot, const urdf::ModelInterface& model) {
  EXPECT_EQ(model.getName(), robot.name);
  ASSERT_EQ(model.links_.size(), robot.components.size());
  ASSERT_EQ(model.joints_.size(), robot.components.size() - 1);  // one root: base
  EXPECT_EQ(model.getRoot()->name, "base");
  int revolute = 0;
  for (const Component& c : robot.components) {
    const auto link = model.getLink(c.name);
    ASSERT_TRUE(link) << c.name;
    EXPECT_EQ(link->collision_array.size(), c.geometry.size()) << c.name;
    if (c.parent < 0)
      continue;
    ASSERT_TRUE(link->parent_joint) << c.name;
    const urdf::Joint& j = *link->parent_joint;
    EXPECT_EQ(j.parent_link_name, robot.components[c.parent].name);
    EXPECT_NEAR(j.parent_to_joint_origin_transform.position.x, c.X_PL0.translation().x(), 1e-12);
    EXPECT_NEAR(j.parent_to_joint_origin_transform.position.z, c.X_PL0.translation().z(), 1e-12);
    if (c.joint == JointType::Revolute) {
      ++revolute;
      EXPECT_EQ(j.type, urdf::Joint::REVOLUTE);
      EXPECT_EQ(j.name, robot.joint_names[c.joint_index]);
      ASSERT_TRUE(j.limits);
      EXPECT_DOUBLE_EQ(j.limits->lower, robot.lower[c.joint_index]) << j.name;
      EXPECT_DOUBLE_EQ(j.limits->upper, robot.upper[c.joint_index]) << j.name;
      EXPECT_GT(j.limits->velocity, 0);
      EXPECT_DOUBLE_EQ(j.axis.z, c.axis.z());
    } else if (c.joint == JointType::Finger) {
      EXPECT_EQ(j.type, urdf::Joint::PRISMATIC);
      ASSERT_TRUE(j.limits);
      EXPECT_DOUBLE_EQ(j.limits->upper, 0.5 * robot.max_opening);
    } else {
      EXPECT_EQ(j.type, urdf::Joint::FIXED);
    }
  }
  EXPECT_EQ(revolute, kNumJoints);
  // The second finger mimics the first: coupled jaws.
  const auto right = model.getLink(robot.components[robot.finger_index[1]].name);
  ASSERT_TRUE(right->parent_joint->mimic);
  EXPECT_EQ(right->parent_joint->mimic->joint_name,
            robot.components[robot.finger_index[0]].name + "_slide");
  // A box's size in metres (the hand: 65 x 84 x 36 mm).
  const auto hand = model.getLink(robot.components[robot.hand_index].name);
  ASSERT_FALSE(hand->collision_array.empty());
  ASSERT_EQ(hand->collision_array[0]->geometry->type, urdf::Geometry::BOX);
  const auto& box = static_cast<const urdf::Box&>(*hand->collision_array[0]->geometry);
  EXPECT_NEAR(box.dim.x, robot.components[robot.hand_index].geometry[0].size.x(), 1e-12);
}

TEST(Urdf, TheRvM1ParsesWithUrdfdomAndMatchesItsDescription) {
  const RobotModel robot = load_robot_model("rv-m1");
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(robot_to_urdf(robot));
  ASSERT_TRUE(model);
  expect_urdf_matches(robot, *model);
}

}  // namespace
}  // namespace vdt
