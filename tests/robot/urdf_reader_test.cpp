// Reading public arms' URDFs (tests/data/robots, README there): the chain, the
// tool link, the gripper, meshes and package:// paths, the side file, and
// malformed descriptions refused with the file and the element named.

#include "vdt/robot/urdf_reader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "../support/input_error.hpp"
#include "../support/temp_dir.hpp"

namespace vdt {
namespace {

std::string robot_file(const std::string& rel) {
  return std::string(VDT_TEST_DATA_DIR) + "/robots/" + rel;
}

std::vector<std::string> chain_names(const ArmDescription& arm) {
  std::vector<std::string> names;
  for (int j : arm.chain) names.push_back(arm.joints[j].name);
  return names;
}

TEST(UrdfReader, Ur5HasSixJointsMeshesResolvedThroughItsPackage) {
  const ArmDescription arm = load_urdf_arm(robot_file("ur5_description/urdf/ur5.urdf"));
  EXPECT_EQ(arm.name, "ur5");
  EXPECT_EQ(chain_names(arm),
            (std::vector<std::string>{"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                                      "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"}));
  EXPECT_EQ(arm.links[arm.root_link].name, "world");  // fixed to base_link
  // REP 199's flange frame, z out of the flange (ee_link beside it has x there).
  EXPECT_EQ(arm.links[arm.tool_link].name, "tool0");
  const ArmJoint& pan = arm.joints[arm.chain[0]];
  EXPECT_EQ(pan.type, ArmJointType::Revolute);
  EXPECT_NEAR(pan.lower, -2 * M_PI, 1e-9);
  EXPECT_NEAR(pan.max_speed, 3.15, 1e-12);
  EXPECT_FALSE(arm.gripper.modelled);
  EXPECT_DOUBLE_EQ(arm.gripper.stroke, kDefaultGripperStroke);
  const ArmLink& shoulder = arm.links[arm.find_link("shoulder_link")];
  ASSERT_EQ(shoulder.collision.size(), 1u);
  EXPECT_EQ(shoulder.collision[0].kind, LinkShape::Kind::Mesh);
  EXPECT_TRUE(std::filesystem::is_regular_file(shoulder.collision[0].mesh_path));
  EXPECT_NE(shoulder.collision[0].mesh_path.find("ur5_description/meshes/shoulder.stl"), std::string::npos);
}

TEST(UrdfReader, PandaHasSevenJointsAndItsFingersAsTheGripper) {
  const ArmDescription arm = load_urdf_arm(robot_file("panda/urdf/panda.urdf"));
  EXPECT_EQ(arm.dof(), 7);
  EXPECT_EQ(arm.links[arm.tool_link].name, "panda_hand_tcp");
  ASSERT_EQ(arm.gripper.joints.size(), 2u);
  EXPECT_TRUE(arm.gripper.modelled);
  const ArmJoint& f2 = arm.joints[arm.find_joint("panda_finger_joint2")];
  EXPECT_EQ(f2.mimic, arm.find_joint("panda_finger_joint1"));
  // Adjacent links never collide with each other.
  EXPECT_TRUE(arm.contact_allowed(arm.find_link("panda_link3"), arm.find_link("panda_link4")));
  EXPECT_FALSE(arm.contact_allowed(arm.find_link("panda_link1"), arm.find_link("panda_link5")));
  const auto pairs = arm.self_collision_pairs();
  EXPECT_FALSE(pairs.empty());
  for (const auto& [a, b] : pairs) EXPECT_FALSE(arm.contact_allowed(a, b));
}

TEST(UrdfReader, KinovaContinuousJointsAreUnbounded) {
  const ArmDescription arm = load_urdf_arm(robot_file("kinova/kinova.urdf"),
                                           {"j2s6s200_end_effector", {}});
  EXPECT_EQ(arm.dof(), 6);
  const ArmJoint& j1 = arm.joints[arm.chain[0]];
  EXPECT_EQ(j1.type, ArmJointType::Continuous);
  EXPECT_TRUE(std::isinf(j1.lower) && j1.lower < 0);
  EXPECT_TRUE(std::isinf(j1.upper) && j1.upper > 0);
  EXPECT_EQ(arm.joints[arm.chain[1]].type, ArmJointType::Revolute);
}

TEST(UrdfReader, TheDefaultToolLinkIsTool0ElseTheDeepestLeaf) {
  // The UR5's tool0 and ee_link are both leaves fixed to wrist_3_link;
  // tool0 wins by REP 199, not by name.
  const ArmDescription ur5 = load_urdf_arm(robot_file("ur5_description/urdf/ur5.urdf"));
  const Isometry3d& X_3E = ur5.joints[ur5.links[ur5.find_link("ee_link")].parent_joint].X_PJ;
  const Isometry3d& X_3T = ur5.joints[ur5.links[ur5.tool_link].parent_joint].X_PJ;
  EXPECT_EQ(ur5.links[ur5.tool_link].name, "tool0");
  // Both hang off wrist_3_link; tool0's z is ee_link's x (the flange normal).
  EXPECT_LT((X_3T.linear().col(2) - X_3E.linear().col(0)).norm(), 1e-9);
  // Without a tool0 the rule is as before: the Panda's and the Kinova's
  // deepest leaf not behind a finger.
  const ArmDescription panda = load_urdf_arm(robot_file("panda/urdf/panda.urdf"));
  EXPECT_EQ(panda.find_link("tool0"), -1);
  EXPECT_EQ(panda.links[panda.tool_link].name, "panda_hand_tcp");
  const ArmDescription kinova = load_urdf_arm(robot_file("kinova/kinova.urdf"));
  EXPECT_EQ(kinova.find_link("tool0"), -1);
  EXPECT_EQ(kinova.links[kinova.tool_link].name, "j2s6s200_end_effector");
  // The side file's or the caller's tool link still comes first.
  const ArmDescription chosen = load_urdf_arm(robot_file("ur5_description/urdf/ur5.urdf"), {"ee_link", {}});
  EXPECT_EQ(chosen.links[chosen.tool_link].name, "ee_link");
}

TEST(UrdfReader, TheToolLinkCanBeChosen) {
  const ArmDescription arm = load_urdf_arm(robot_file("ur5_description/urdf/ur5.urdf"), {"wrist_2_link", {}});
  EXPECT_EQ(arm.dof(), 5);
  const std::string msg = test::input_error_of(
      [] { load_urdf_arm(robot_file("ur5_description/urdf/ur5.urdf"), {"flange", {}}); });
  EXPECT_NE(msg.find("ur5.urdf"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no link called \"flange\""), std::string::npos) << msg;
}

class UrdfReaderFiles : public ::testing::Test {
 protected:
  std::string file(const std::string& name) const { return tmp_.file(name); }
  test::TempDir tmp_;
};

std::string two_link_urdf(const std::string& joint_extra, const std::string& geometry = "<box size=\"0.1 0.1 0.1\"/>") {
  return "<?xml version=\"1.0\"?>\n<robot name=\"two\">\n"
         "  <link name=\"base\"><collision><geometry>" + geometry + "</geometry></collision></link>\n"
         "  <link name=\"arm\"/>\n"
         "  <joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"arm\"/>" +
         joint_extra + "</joint>\n</robot>\n";
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST_F(UrdfReaderFiles, MalformedDescriptionsAreRefusedNamingTheElement) {
  const std::string path = file("arm.urdf");
  const auto error_of = [&](const std::string& text) {
    write(path, text);
    return test::input_error_of([&] { load_urdf_arm(path); });
  };
  EXPECT_NE(error_of("<robot").find("not a URDF"), std::string::npos);
  EXPECT_NE(error_of(two_link_urdf("<axis xyz=\"0 0 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>"))
                .find("joint j1: axis must not be zero"), std::string::npos);
  EXPECT_NE(error_of(two_link_urdf("<axis xyz=\"0 0 1\"/><limit lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"1\"/>"))
                .find("joint j1: limit lower"), std::string::npos);
  const std::string missing_mesh = error_of(two_link_urdf(
      "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>", "<mesh filename=\"package://nowhere/m.stl\"/>"));
  EXPECT_NE(missing_mesh.find("mesh package://nowhere/m.stl"), std::string::npos) << missing_mesh;
  EXPECT_NE(missing_mesh.find("not found"), std::string::npos) << missing_mesh;
}

TEST_F(UrdfReaderFiles, TooManyJointsAreRefused) {
  std::string text = "<robot name=\"snake\"><link name=\"l0\"/>";
  for (int i = 1; i <= kMaxArmJoints + 1; ++i)
    text += "<link name=\"l" + std::to_string(i) + "\"/><joint name=\"j" + std::to_string(i) +
            "\" type=\"continuous\"><parent link=\"l" + std::to_string(i - 1) + "\"/><child link=\"l" +
            std::to_string(i) + "\"/><origin xyz=\"0 0 0.1\"/></joint>";
  text += "</robot>";
  const std::string path = file("snake.urdf");
  write(path, text);
  const std::string msg = test::input_error_of([&] { load_urdf_arm(path); });
  EXPECT_NE(msg.find("13 movable joints; vdt moves 1 to 12"), std::string::npos) << msg;
}

TEST_F(UrdfReaderFiles, PackagePathsAndTheSideFile) {
  const std::string urdf = file("arm.urdf");
  std::filesystem::create_directories(file("pkgs/mine/meshes"));
  write(file("pkgs/mine/meshes/m.stl"), "solid m\nendsolid m\n");
  write(urdf, two_link_urdf("<axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"0\"/>",
                            "<mesh filename=\"package://mine/meshes/m.stl\"/>"));
  const ArmDescription arm = load_urdf_arm(urdf, {"", {file("pkgs")}});
  EXPECT_EQ(arm.links[arm.find_link("base")].collision[0].mesh_path, file("pkgs/mine/meshes/m.stl"));
  EXPECT_DOUBLE_EQ(arm.joints[arm.chain[0]].max_speed, kDefaultAngularSpeed);  // velocity 0: the default

  write(file("arm.vdt.json"), R"({"format": "vdt-arm", "version": 1, "units": {"length": "mm", "angle": "deg"},
    "tool_link": "arm", "joint_speeds": [90], "gripper": {"stroke": 85, "force": 20},
    "allowed_contacts": [["base", "arm"]]})");
  const ArmDescription side = load_urdf_arm(urdf, {"", {file("pkgs")}});
  EXPECT_NEAR(side.joints[side.chain[0]].max_speed, M_PI / 2, 1e-12);
  EXPECT_NEAR(side.gripper.stroke, 0.085, 1e-12);
  EXPECT_DOUBLE_EQ(side.gripper.force, 20);
  EXPECT_DOUBLE_EQ(side.gripper.speed, kDefaultGripperSpeed);

  write(file("arm.vdt.json"), R"({"format": "vdt-arm", "version": 1, "units": {"length": "mm", "angle": "deg"},
    "joint_speed": [90]})");
  const std::string msg = test::input_error_of([&] { load_urdf_arm(urdf, {"", {file("pkgs")}}); });
  EXPECT_NE(msg.find("arm.vdt.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find("joint_speed"), std::string::npos) << msg;
}

TEST(UrdfReader, UrdfPathsAreRecognisedByTheirExtension) {
  EXPECT_TRUE(is_urdf_path("arm.urdf"));
  EXPECT_TRUE(is_urdf_path("/x/ARM.URDF"));
  EXPECT_FALSE(is_urdf_path("rv-m1"));
  EXPECT_FALSE(is_urdf_path("rv-m1.json"));
}

}  // namespace
}  // namespace vdt
