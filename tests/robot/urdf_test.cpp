// The URDF written for other tools, read back with urdfdom's parser and with
// vdt's own URDF reader: the same arm, link by link.

#include "vdt/robot/urdf.hpp"

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <random>

#include "support/test_arms.hpp"
#include "vdt/robot/arm_model.hpp"
#include "vdt/robot/kinematics.hpp"
#include "vdt/robot/urdf_reader.hpp"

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
  // Top speeds as the description has them.
  EXPECT_DOUBLE_EQ(model.getJoint("J1")->limits->velocity, robot.joint_speed[0]);
  EXPECT_DOUBLE_EQ(model.getJoint(robot.components[robot.finger_index[0]].name + "_slide")
                       ->limits->velocity,
                   0.5 * robot.finger_speed);
}

// `robot` written as URDF and read back by vdt's reader, with `tool_link`
// ("" for the default).
RobotModel read_back(const RobotModel& robot, const std::string& tool_link = "") {
  return robot_model_from_arm(std::make_shared<const ArmDescription>(
      parse_urdf_arm(robot_to_urdf(robot), robot.source_path, UrdfOptions{tool_link, {}})));
}

// Joints drawn uniformly within the ranges of `robot`.
Joints random_joints(const RobotModel& robot, std::mt19937& rng) {
  Joints q = robot.zero_joints();
  for (int j = 0; j < robot.dof(); ++j)
    q[j] = std::uniform_real_distribution<double>(robot.lower[j], robot.upper[j])(rng);
  return q;
}

// Every component of `a` is where the component of the same name of `b` is,
// over 200 random configurations [m].
void expect_same_links(const RobotModel& a, const RobotModel& b) {
  ASSERT_EQ(a.dof(), b.dof());
  RobotFrames fa, fb;
  fa.resize(a);
  fb.resize(b);
  std::mt19937 rng(26);
  for (int n = 0; n < 200; ++n) {
    const Joints q = random_joints(a, rng);
    forward_kinematics(a, q, 0.5 * a.max_opening, fa);
    forward_kinematics(b, q, 0.5 * a.max_opening, fb);
    for (size_t i = 0; i < a.components.size(); ++i) {
      const int k = b.find(a.components[i].name);
      ASSERT_GE(k, 0) << a.components[i].name;
      EXPECT_TRUE(fa.X_WL[i].isApprox(fb.X_WL[k], 1e-9)) << a.components[i].name << " at " << n;
    }
  }
}

// The RV-M1 is one description among others: its URDF, read as any arm's
// with its hand for the tool link, moves every link as the closed form does
// and names J1..J5 with their ranges and speeds.
TEST(Urdf, TheRvM1sUrdfReadBackAsAnyArmMovesEveryLinkAsTheClosedFormDoes) {
  const RobotModel rv = load_robot_model("rv-m1");
  const RobotModel arm = read_back(rv, rv.components[rv.hand_index].name);
  EXPECT_FALSE(arm.closed_form());
  expect_same_links(rv, arm);
  EXPECT_EQ(arm.joint_names, rv.joint_names);
  for (int j = 0; j < rv.dof(); ++j) {
    EXPECT_DOUBLE_EQ(arm.lower[j], rv.lower[j]);
    EXPECT_DOUBLE_EQ(arm.upper[j], rv.upper[j]);
    EXPECT_DOUBLE_EQ(arm.joint_speed[j], rv.joint_speed[j]);
  }
  EXPECT_DOUBLE_EQ(arm.max_opening, rv.max_opening);
}

// Any arm written back: its meshes, its joints and its fingers (the Panda's
// own; the UR5 has none and gets the default ones again).
TEST(Urdf, AnArmsUrdfWrittenBackKeepsItsLinksMeshesAndJoints) {
  for (const char* urdf : {test::kPandaUrdf, test::kUr5Urdf}) {
    SCOPED_TRACE(urdf);
    const RobotModel arm = test::load_test_arm(urdf);
    const RobotModel back = read_back(arm);
    expect_same_links(arm, back);
    EXPECT_EQ(back.joint_names, arm.joint_names);
    EXPECT_EQ(back.components.size(), arm.components.size());
    int meshes = 0;
    for (const Component& c : back.components)
      for (const Geometry& g : c.geometry)
        meshes += g.shape == Geometry::Shape::Mesh && !g.mesh_path.empty();
    EXPECT_GT(meshes, 0);
  }
}

// A prismatic chain joint stays prismatic, with its range and speed.
TEST(Urdf, APrismaticChainJointIsWrittenAsOne) {
  const std::string text = R"(<robot name="slider">
  <link name="base"/><link name="carriage"/><link name="arm"/><link name="tool0"/>
  <joint name="slide" type="prismatic"><parent link="base"/><child link="carriage"/>
    <axis xyz="1 0 0"/><limit lower="-0.2" upper="0.3" effort="1" velocity="0.25"/></joint>
  <joint name="turn" type="revolute"><parent link="carriage"/><child link="arm"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="flange" type="fixed"><parent link="arm"/><child link="tool0"/><origin xyz="0.2 0 0"/></joint>
</robot>)";
  const RobotModel slider = robot_model_from_arm(
      std::make_shared<const ArmDescription>(parse_urdf_arm(text, "slider.urdf", UrdfOptions{})));
  ASSERT_EQ(slider.dof(), 2);
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(robot_to_urdf(slider));
  ASSERT_TRUE(model);
  const auto slide = model->getJoint("slide");
  ASSERT_TRUE(slide && slide->limits);
  EXPECT_EQ(slide->type, urdf::Joint::PRISMATIC);
  EXPECT_DOUBLE_EQ(slide->limits->lower, -0.2);
  EXPECT_DOUBLE_EQ(slide->limits->upper, 0.3);
  EXPECT_DOUBLE_EQ(slide->limits->velocity, 0.25);
  expect_same_links(slider, read_back(slider));
}

TEST(Urdf, TheRvM1ParsesWithUrdfdomAndMatchesItsDescription) {
  const RobotModel robot = load_robot_model("rv-m1");
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(robot_to_urdf(robot));
  ASSERT_TRUE(model);
  expect_urdf_matches(robot, *model);
}

}  // namespace
}  // namespace vdt
