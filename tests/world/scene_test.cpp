#include "vdt/world/scene.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>

#include "support/bundled_files.hpp"
#include "support/input_error.hpp"
#include "support/temp_dir.hpp"
#include "support/test_arms.hpp"
#include "vdt/core/units.hpp"
#include "vdt/world/collision.hpp"

namespace vdt {
namespace {

// The example of issue 3, with object2 added so its goal resolves.
const char* kScene = R"({"format": "vdt-scene", "version": 1,
 "units": {"length": "mm", "angle": "deg"},
 "robot": {"model": "rv-m1", "tool_length": 110, "joints": [0, 0, 0, 0, 0]},
 "objects": [
   {"name": "object1", "shape": "box", "size": [30, 30, 30],
    "position": [300, 200, 0], "rpy": [0, 0, 0], "movable": true},
   {"name": "object2", "shape": "box", "size": [20, 20, 20],
    "position": [300, 300, 0], "movable": true, "color": [0.9, 0.2, 0.2]},
   {"name": "shaft", "shape": "cylinder", "radius": 14, "length": 30,
    "position": [-120, 280, 0], "movable": true},
   {"name": "block", "shape": "block_with_hole", "size": [80, 80, 120],
    "hole_radius": 14.5, "hole_depth": 100, "position": [0, 300, 0],
    "movable": false}
 ],
 "goals": [{"type": "on_top_of", "object": "object2", "support": "object1",
            "tolerance": 2}]
})";

// Version 1 turned J1 the other way: its starting J1 is read negated;
// version 2 (J1 clockwise seen from above) and 3 (which adds robot.urdf) as
// written; 4 is refused.
TEST(Scene, Version1StartingJointsAreConverted) {
  Json j = Json::parse(kScene);
  j["robot"]["joints"] = {30, 10, -20, 0, 5};
  EXPECT_NEAR(rad_to_deg(parse_scene(j, "v1.json").initial_joints[0]), -30, 1e-12);
  EXPECT_NEAR(rad_to_deg(parse_scene(j, "v1.json").initial_joints[4]), 5, 1e-12);
  j["version"] = 2;
  EXPECT_NEAR(rad_to_deg(parse_scene(j, "v2.json").initial_joints[0]), 30, 1e-12);
  j["version"] = 3;
  EXPECT_NEAR(rad_to_deg(parse_scene(j, "v3.json").initial_joints[0]), 30, 1e-12);
  j["version"] = 4;
  EXPECT_EQ(test::input_error_of([&] { parse_scene(j, "v4.json"); }),
            "v4.json: version: unsupported version 4, expected 1, 2 or 3");
}

// The bundled scenes are version 2 and load.
TEST(Scene, BundledScenesLoad) {
  for (const char* name : {"experiment1", "experiment2", "experiment3", "pick_and_place",
                           "tray_and_ball", "mesh_parts"}) {
    const std::string path = std::string(VDT_SOURCE_DATA_DIR) + "/../scenes/" + name + ".json";
    const Scene s = load_scene(path);
    EXPECT_EQ(s.json["version"], kSceneFormatVersion) << name;
    EXPECT_NO_THROW(load_scene_robot(s)) << name;  // no overlap at the start
  }
  // pick_and_place starts with J1 = +45 (it was -45 in version 1): the same pose.
  const Scene pp = load_scene(test::default_scene_path());
  EXPECT_NEAR(rad_to_deg(pp.initial_joints[0]), 45, 1e-12);
}

TEST(Scene, ParsesTheIssueExample) {
  const Scene s = parse_scene(Json::parse(kScene), "example.json");
  ASSERT_EQ(s.objects.size(), 4u);
  EXPECT_EQ(s.objects[0].shape, ObjectShape::Box);
  EXPECT_TRUE(s.objects[0].size.isApprox(Vector3d(0.03, 0.03, 0.03)));
  EXPECT_TRUE(s.objects[0].X_WO.translation().isApprox(Vector3d(0.3, 0.2, 0)));
  EXPECT_EQ(s.objects[2].shape, ObjectShape::Cylinder);
  EXPECT_DOUBLE_EQ(s.objects[2].radius, 0.014);
  EXPECT_EQ(s.objects[3].shape, ObjectShape::BlockWithHole);
  EXPECT_DOUBLE_EQ(s.objects[3].hole_depth, 0.1);
  EXPECT_FALSE(s.objects[3].movable);
  EXPECT_DOUBLE_EQ(s.tool_length, 0.110);
  ASSERT_EQ(s.goals.size(), 1u);
  EXPECT_EQ(s.goals[0].type, GoalType::OnTopOf);
  EXPECT_DOUBLE_EQ(s.goals[0].tolerance, 0.002);
  EXPECT_EQ(s.find("shaft"), 2);
}

std::string error_after(const std::function<void(Json&)>& edit) {
  Json j = Json::parse(kScene);
  edit(j);
  return test::input_error_of([&] { parse_scene(j, "s.json"); });
}

TEST(Scene, MalformedScenesNameFileFieldAndValue) {
  EXPECT_EQ(error_after([](Json& j) { j["objects"][0]["size"][2] = -1; }),
            "s.json: objects[0].size: sizes must be positive, got -1");
  EXPECT_EQ(error_after([](Json& j) { j["objects"][1]["name"] = "object1"; }),
            "s.json: objects[1].name: duplicate object name \"object1\"");
  EXPECT_EQ(error_after([](Json& j) { j["objects"][0]["weight"] = 1; }),
            "s.json: objects[0].weight: unknown field");
  EXPECT_EQ(error_after([](Json& j) {
              j["objects"][0]["position"] = {1, "x", 2};
            }),
            "s.json: objects[0].position[1]: expected a number, got \"x\"");
  EXPECT_EQ(error_after([](Json& j) { j["objects"][2]["radius"] = "wide"; }),
            "s.json: objects[2].radius: expected a number, got \"wide\"");
  EXPECT_EQ(error_after([](Json& j) { j["objects"][2]["shape"] = "cone"; }),
            "s.json: objects[2].shape: unknown value \"cone\", expected one of \"box\", "
            "\"cylinder\", \"block_with_hole\", \"sphere\", \"compound\", \"mesh\"");
  EXPECT_EQ(error_after([](Json& j) { j["goals"][0]["support"] = "table"; }),
            "s.json: goals[0].support: unknown object \"table\"");
  EXPECT_EQ(error_after([](Json& j) { j["units"]["length"] = "m"; }),
            "s.json: units.length: unsupported unit \"m\", expected \"mm\"");
  EXPECT_EQ(error_after([](Json& j) { j["objects"][3]["hole_radius"] = 45; }),
            "s.json: objects[3].hole_radius: the hole must fit inside the block's top face");
  EXPECT_EQ(error_after([](Json& j) {
              j["robot"]["joints"] = {0, 0, 0};
            }),
            "s.json: robot.joints: expected 5 numbers, got 3");
  EXPECT_EQ(error_after([](Json& j) { j.erase("objects"); }),
            "s.json: objects: missing required field");
  EXPECT_EQ(
      error_after([](Json& j) { j["objects"][0]["aux_lines"] = "some"; }),
      "s.json: objects[0].aux_lines: unknown value \"some\", expected one of \"auto\", \"none\"");
}

// Issue 29: a hole anywhere in its block, and an "at" goal by yaw.
TEST(Scene, AHoleOffsetAndAnAtGoalByYawAreRead) {
  Json j = Json::parse(kScene);
  j["objects"][3]["hole_offset"] = {-20, 10};
  j["goals"].push_back(
      {{"type", "at"}, {"object", "object1"}, {"position", {0, 300, 120}}, {"yaw", 30}});
  const Scene scene = parse_scene(j, "s.json");
  const SceneObject& block = scene.objects[3];
  EXPECT_NEAR(block.hole_offset.x(), -0.020, 1e-12);
  EXPECT_NEAR(block.hole_offset.y(), 0.010, 1e-12);
  EXPECT_TRUE(block.hole_mouth_O().isApprox(Vector3d(-0.020, 0.010, 0.120)));
  EXPECT_TRUE(block.hole_floor_O().isApprox(Vector3d(-0.020, 0.010, 0.020)));
  EXPECT_DOUBLE_EQ(block.yaw_symmetry(), 2 * kPi);  // the offset hole breaks the symmetry
  EXPECT_DOUBLE_EQ(scene.objects[0].yaw_symmetry(), kPi / 2);
  EXPECT_DOUBLE_EQ(scene.objects[2].yaw_symmetry(), 0.0);
  const Goal& at = scene.goals.back();
  EXPECT_TRUE(at.yaw_only);
  EXPECT_NEAR(at.tolerance_angle, deg_to_rad(5.0), 1e-12);
  EXPECT_NEAR(at.X_WO.linear().col(0).y(), 0.5, 1e-12);  // turned 30 deg
  // Without an offset the hole stays centred.
  EXPECT_TRUE(parse_scene(Json::parse(kScene), "s.json").objects[3].hole_offset.isZero());
}

TEST(Scene, BadHoleOffsetsAndAtGoalsAreRefused) {
  EXPECT_EQ(error_after([](Json& j) {
              j["objects"][3]["hole_offset"] = {30, 0};
            }),
            "s.json: objects[3].hole_offset: the hole must fit inside the block's top face");
  EXPECT_EQ(error_after([](Json& j) { j["objects"][3]["hole_offset"] = {1}; }),
            "s.json: objects[3].hole_offset: expected 2 numbers, got 1");
  EXPECT_EQ(error_after([](Json& j) {
              j["objects"][0]["hole_offset"] = {1, 1};
            }),
            "s.json: objects[0].hole_offset: unknown field");
  EXPECT_EQ(error_after([](Json& j) {
              j["goals"][0] = {{"type", "at"},
                               {"object", "object1"},
                               {"position", {0, 300, 0}},
                               {"yaw", 10},
                               {"rpy", {0, 0, 10}}};
            }),
            "s.json: goals[0].yaw: give either \"yaw\" or \"rpy\", not both");
}

// Issue 18, defects 8 to 10: the scene's robot fields are checked in the scene,
// and its robot.model is only ever a bundled description's name.
TEST(Scene, RobotFieldsAreCheckedAndTheModelIsNeverAPath) {
  for (const std::string name : {"../data/robots/rv-m1", "/etc/passwd", "rv-m1.json", "nosuch", ""})
    EXPECT_EQ(
        error_after([&](Json& j) {
          j["robot"]["model"] = name;
        }).rfind("s.json: robot.model: unknown robot \"" + name + "\" (bundled: \"rv-m1\"", 0),
        0u)
        << name;
  EXPECT_EQ(error_after([](Json& j) { j["robot"]["tool_length"] = 5000; }),
            "s.json: robot.tool_length: tool length 5000 mm out of range (0, 1000]");
  EXPECT_EQ(error_after([](Json& j) { j["objects"][0]["size"][0] = 1e308; }),
            "s.json: objects[0].size[0]: number 1e+308 out of range [-1e+09, 1e+09]");

  Json j = Json::parse(kScene);
  j["robot"]["joints"][2] = 500;
  const Scene scene = parse_scene(j, "s.json");
  try {
    load_scene_robot(scene);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "s.json: robot.joints[2]: J3 = 500 deg outside the robot's range [-110, 0] deg");
  }
}

// Defect 1: a scene of 60 000 nested objects crashed every command reading it.
TEST(Scene, DeeplyNestedSceneIsRefused) {
  std::string text = R"({"format": "vdt-scene", "description": )";
  for (int i = 0; i < 60000; ++i)
    text += "{\"a\": ";
  text += "0";
  text += std::string(60000, '}') + "}";
  const std::string path = ::testing::TempDir() + "deep_scene.json";
  FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fwrite(text.data(), 1, text.size(), f);
  std::fclose(f);
  try {
    load_scene(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nesting deeper than 64 levels"), std::string::npos);
  }
  std::remove(path.c_str());
}

TEST(Scene, NonFiniteNumbersAreRefused) {
  // JSON has no NaN literal; nlohmann can still hold one when built in code.
  Json j = Json::parse(kScene);
  j["objects"][0]["position"][0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(parse_scene(j, "s.json"), InputError);
}

// The shapes of issue 15: a sphere (frame at its bottom point), a compound
// (parts posed in O) and their sizes, volumes and heights.
TEST(Scene, SphereAndCompoundAreRead) {
  Json j = Json::parse(kScene);
  j["objects"].push_back(
      {{"name", "ball"}, {"shape", "sphere"}, {"radius", 10}, {"position", {200, -100, 0}}});
  j["objects"].push_back({{"name", "tray"},
                          {"shape", "compound"},
                          {"position", {200, 100, 0}},
                          {"parts",
                           {{{"shape", "box"}, {"size", {60, 40, 4}}, {"position", {0, 0, 0}}},
                            {{"shape", "box"}, {"size", {4, 40, 20}}, {"position", {-28, 0, 4}}},
                            {{"shape", "cylinder"},
                             {"radius", 3},
                             {"length", 10},
                             {"position", {28, 0, 4}},
                             {"rpy", {0, 90, 0}}}}}});
  const Scene s = parse_scene(j, "s.json");
  const SceneObject& ball = s.objects[4];
  EXPECT_EQ(ball.shape, ObjectShape::Sphere);
  EXPECT_DOUBLE_EQ(ball.radius, 0.010);
  EXPECT_DOUBLE_EQ(ball.height(), 0.020);
  EXPECT_NEAR(ball.volume(), 4.0 / 3.0 * kPi * 1e-6, 1e-15);
  const SceneObject& tray = s.objects[5];
  ASSERT_EQ(tray.parts.size(), 3u);
  EXPECT_EQ(tray.parts[2].shape, ObjectShape::Cylinder);
  EXPECT_TRUE(tray.parts[1].X_OP.translation().isApprox(Vector3d(-0.028, 0, 0.004)));
  EXPECT_NEAR(tray.height(), 0.024, 1e-12);
  EXPECT_NEAR(tray.volume(), 60 * 40 * 4e-9 + 4 * 40 * 20e-9 + kPi * 9 * 10e-9, 1e-15);
  EXPECT_STREQ(to_string(ObjectShape::Compound), "compound");
}

// Mass [g] or density [kg/m^3] and friction, with their defaults; the table's friction.
TEST(Scene, MassDensityAndFrictionWithDefaults) {
  Json j = Json::parse(kScene);
  j["objects"][0]["mass"] = 54;       // 30 mm cube of 2000 kg/m^3
  j["objects"][1]["density"] = 2700;  // aluminium, 20 mm cube
  j["objects"][1]["friction"] = 0.8;
  j["table"] = {{"friction", 0.3}};
  const Scene s = parse_scene(j, "s.json");
  EXPECT_DOUBLE_EQ(s.objects[0].mass, 0.054);
  EXPECT_TRUE(s.objects[0].mass_given);
  EXPECT_DOUBLE_EQ(s.objects[0].friction, 0.5);
  EXPECT_NEAR(s.objects[1].mass, 2700 * 8e-6, 1e-12);
  EXPECT_FALSE(s.objects[1].mass_given);
  EXPECT_DOUBLE_EQ(s.objects[1].friction, 0.8);
  EXPECT_NEAR(s.objects[2].mass, 700 * kPi * 0.014 * 0.014 * 0.03, 1e-12);  // wood by default
  EXPECT_DOUBLE_EQ(s.table_friction, 0.3);
  EXPECT_DOUBLE_EQ(parse_scene(Json::parse(kScene), "s.json").table_friction, 0.5);
}

TEST(Scene, BadMassDensityFrictionAndPartsAreRefused) {
  EXPECT_EQ(error_after([](Json& j) { j["objects"][0]["mass"] = 0; }),
            "s.json: objects[0].mass: expected a positive number, got 0");
  EXPECT_EQ(error_after([](Json& j) { j["objects"][0]["mass"] = 200000; }),
            "s.json: objects[0].mass: mass 200000 g out of range (0, 100000]");
  EXPECT_EQ(error_after([](Json& j) {
              j["objects"][0]["mass"] = 10;
              j["objects"][0]["density"] = 10;
            }),
            "s.json: objects[0].density: give either \"mass\" or \"density\", not both");
  EXPECT_EQ(error_after([](Json& j) { j["objects"][0]["density"] = -1; }),
            "s.json: objects[0].density: expected a positive number, got -1");
  EXPECT_EQ(error_after([](Json& j) { j["objects"][0]["density"] = 100000; }),
            "s.json: objects[0].density: density 100000 kg/m^3 out of range (0, 25000]");
  EXPECT_EQ(error_after([](Json& j) {
              j["objects"][0]["friction"] = -0.1;
            }).rfind("s.json: objects[0].friction: ", 0),
            0u);
  EXPECT_EQ(error_after([](Json& j) { j["objects"][0]["friction"] = "high"; }),
            "s.json: objects[0].friction: expected a number, got \"high\"");
  EXPECT_EQ(error_after([](Json& j) {
              j["table"] = {{"friction", 11}};
            }).rfind("s.json: table.friction: ", 0),
            0u);
  EXPECT_EQ(error_after([](Json& j) {
              j["table"] = {{"color", 1}};
            }),
            "s.json: table.color: unknown field");
  EXPECT_EQ(error_after([](Json& j) {
              j["objects"][0] = {{"name", "c"},
                                 {"shape", "compound"},
                                 {"position", {0, 0, 0}},
                                 {"parts", Json::array()}};
            }),
            "s.json: objects[0].parts: expected a non-empty array of parts");
  EXPECT_EQ(error_after([](Json& j) {
              j["objects"][0] = {{"name", "c"},
                                 {"shape", "compound"},
                                 {"position", {0, 0, 0}},
                                 {"parts", {{{"shape", "mesh"}, {"position", {0, 0, 0}}}}}};
            }),
            "s.json: objects[0].parts[0].shape: unknown value \"mesh\", expected one of "
            "\"box\", \"cylinder\", \"sphere\"");
  EXPECT_EQ(error_after([](Json& j) { j["objects"][2]["shape"] = "sphere"; }),
            "s.json: objects[2].length: unknown field");
}

// Scene version 3 (issue 26): the robot from any arm's URDF.

// A version-3 scene of the UR5 at `joints` [deg], with no objects.
Json ur5_scene_json(const Json& joints = {0, -90, 0, -90, 0, 0}) {
  return {{"format", "vdt-scene"},
          {"version", 3},
          {"units", {{"length", "mm"}, {"angle", "deg"}}},
          {"robot", {{"urdf", test::kUr5Urdf}, {"tool_link", "tool0"}, {"joints", joints}}},
          {"objects", Json::array()}};
}

// Where the test scenes "are" (parse_scene reads the URDF relative to it).
std::string scene_among_the_arms() {
  return test::test_arm_path("scene.json");
}

// What loading the UR5 scene after `edit` says, after its "FILE: ".
std::string ur5_scene_error(const std::function<void(Json&)>& edit) {
  Json j = ur5_scene_json();
  edit(j);
  const std::string source = scene_among_the_arms();
  const std::string msg = test::input_error_of([&] { load_scene_robot(parse_scene(j, source)); });
  return msg.rfind(source + ": ", 0) == 0 ? msg.substr(source.size() + 2) : "(not at the scene) " + msg;
}

TEST(SceneUrdf, TheUr5SceneLoadsWithItsUrdfAbsoluteAndSixJointsInRad) {
  const Scene s = parse_scene(ur5_scene_json({10, -80, 70, -60, -90, 30}), scene_among_the_arms());
  const std::string urdf =
      std::filesystem::absolute(test::test_arm_path(test::kUr5Urdf)).lexically_normal().string();
  EXPECT_EQ(s.robot_urdf, urdf);
  EXPECT_TRUE(std::filesystem::path(s.robot_urdf).is_absolute());
  EXPECT_EQ(s.robot_tool_link, "tool0");
  ASSERT_EQ(s.initial_joints.size(), 6u);
  const double deg[] = {10, -80, 70, -60, -90, 30};
  for (int k = 0; k < 6; ++k)
    EXPECT_NEAR(s.initial_joints[k], deg_to_rad(deg[k]), 1e-15) << k;
  // The embedded JSON (what a program keeps) names the URDF absolutely.
  EXPECT_EQ(s.json["robot"]["urdf"], urdf);
  EXPECT_EQ(s.json["robot"]["tool_link"], "tool0");
  const RobotModel robot = load_scene_robot(s);
  EXPECT_EQ(robot.dof(), 6);
  EXPECT_EQ(robot.joint_names[2], "elbow_joint");
}

// From a file: the URDF relative to the scene file's folder, and the
// embedded JSON read again from anywhere gives the same robot.
TEST(SceneUrdf, AScenesUrdfIsRelativeToTheSceneFile) {
  const test::TempDir dir("scene_urdf");
  const std::filesystem::path relative =
      std::filesystem::relative(test::test_arm_path(test::kUr5Urdf), dir.path());
  Json j = ur5_scene_json();
  j["robot"]["urdf"] = relative.string();
  std::ofstream(dir.file("ur5.json")) << j.dump();
  const Scene s = load_scene(dir.file("ur5.json"));
  EXPECT_TRUE(std::filesystem::equivalent(s.robot_urdf, test::test_arm_path(test::kUr5Urdf)));
  EXPECT_EQ(parse_scene(s.json, "elsewhere/embedded.json").robot_urdf, s.robot_urdf);
  EXPECT_NO_THROW(load_scene_robot(s));
}

TEST(SceneUrdf, AUrdfNeedsVersion3AndNoModelOrToolLength) {
  EXPECT_EQ(ur5_scene_error([](Json& j) { j["version"] = 2; }),
            "robot.urdf: a robot from a URDF needs scene version 3");
  EXPECT_EQ(ur5_scene_error([](Json& j) { j["robot"]["model"] = "rv-m1"; }),
            "robot.model: not with \"urdf\"");
  EXPECT_EQ(ur5_scene_error([](Json& j) { j["robot"]["tool_length"] = 110; }),
            "robot.tool_length: not with \"urdf\"");
  EXPECT_EQ(ur5_scene_error([](Json& j) { j["robot"]["joint_speeds"] = 1; }),
            "robot.joint_speeds: unknown field");
}

TEST(SceneUrdf, JointsMustBeTheArmsCountAndInItsRanges) {
  EXPECT_EQ(ur5_scene_error([](Json& j) { j["robot"]["joints"] = {0, -90, 0, -90, 0}; }),
            "robot.joints: expected 6 numbers, got 5");
  EXPECT_EQ(ur5_scene_error([](Json& j) { j["robot"]["joints"][2] = 200; }),
            "robot.joints[2]: elbow_joint = 200 deg outside the robot's range "
            "[-180, 180] deg");
  // The Kinova's joint 5 turns in [30, 330] deg: 0 is out, and without
  // joints each starts at 0 brought into its range.
  Json kinova = ur5_scene_json({275, 175, 78, 243, 0, 75});
  kinova["robot"] = {{"urdf", "kinova/kinova.urdf"}, {"joints", {275, 175, 78, 243, 0, 75}}};
  EXPECT_EQ(
      test::input_error_of([&] { load_scene_robot(parse_scene(kinova, scene_among_the_arms())); }),
      scene_among_the_arms() +
          ": robot.joints[4]: j2s6s200_joint_5 = 0 deg outside the robot's range [30, 330] deg");
  kinova["robot"].erase("joints");
  const Scene rest = parse_scene(kinova, scene_among_the_arms());
  ASSERT_EQ(rest.initial_joints.size(), 6u);
  EXPECT_NEAR(rad_to_deg(rest.initial_joints[4]), 30, 1e-9);
  EXPECT_NEAR(rad_to_deg(rest.initial_joints[0]), 0, 1e-12);
}

// The upper arm straight up and the forearm folded back down along it
// (self_collision_test's folded UR5, 3.1 rad at the elbow): the start is
// refused at load, naming the file, robot.joints and the two links.
TEST(SceneUrdf, StartJointsThatFoldTheArmIntoItselfAreRefused) {
  const std::string msg = ur5_scene_error(
      [](Json& j) { j["robot"]["joints"] = {0, -90, rad_to_deg(3.1), 0, 0, 0}; });
  EXPECT_EQ(msg.rfind("robot.joints: the arm collides with itself at its start joints: ", 0), 0u)
      << msg;
  EXPECT_NE(msg.find(" penetrates "), std::string::npos) << msg;
  EXPECT_NE(msg.find("_link"), std::string::npos) << msg;
  EXPECT_NE(msg.find(" mm"), std::string::npos) << msg;
  // The scene's file is named (ur5_scene_error strips it when it leads).
  EXPECT_EQ(msg.find("(not at the scene)"), std::string::npos) << msg;
  // The same arm upright, clear of itself, loads.
  EXPECT_NO_THROW(load_scene_robot(parse_scene(ur5_scene_json({0, -90, 0, -90, 0, 0}), scene_among_the_arms())));
}

// One rule for all arms: the RV-M1's start joints are checked against its
// ranges by the same check_scene_start (and it has no self pairs).
TEST(SceneStart, TheRvM1AndAUrdfArmShareTheStartCheck) {
  Scene rv;
  rv.source = "rv.json";
  const RobotModel rv_m1 = load_bundled_robot_model("rv-m1", -1);
  rv.initial_joints = rv_m1.home;
  EXPECT_NO_THROW(check_scene_start(rv_m1, rv));
  rv.initial_joints[2] = deg_to_rad(500);
  EXPECT_EQ(test::input_error_of([&] { check_scene_start(rv_m1, rv); }),
            "rv.json: robot.joints[2]: J3 = 500 deg outside the robot's range [-110, 0] deg");
  Scene ur5 = parse_scene(ur5_scene_json(), scene_among_the_arms());
  const RobotModel arm = load_scene_robot(ur5);
  ur5.initial_joints[2] = 3.1;
  ur5.initial_joints[3] = 0;
  EXPECT_NE(test::input_error_of([&] { check_scene_start(arm, ur5); }).find("robot.joints: the arm collides with itself"),
            std::string::npos);
}

}  // namespace
}  // namespace vdt
