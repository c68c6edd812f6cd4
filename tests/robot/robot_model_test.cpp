#include "vdt/robot/robot_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "support/input_error.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/core/units.hpp"

namespace vdt {
namespace {

const std::string kPath = std::string(VDT_SOURCE_DATA_DIR) + "/robots/rv-m1.json";

TEST(RobotModel, LoadsTheNineComponentsByName) {
  const RobotModel m = load_robot_model("rv-m1");
  ASSERT_EQ(m.components.size(), 9u);
  const char* names[] = {"base",  "waist", "body",        "upper_arm",   "forearm",
                         "wrist", "hand",  "finger_left", "finger_right"};
  for (int i = 0; i < 9; ++i)
    EXPECT_EQ(m.components[i].name, names[i]);
  EXPECT_EQ(m.name, "rv-m1");
  EXPECT_EQ(m.hand_index, 6);
  EXPECT_EQ(m.finger_index[0], 7);
  EXPECT_EQ(m.finger_index[1], 8);
  EXPECT_EQ(m.content_hash.rfind("fnv1a64:", 0), 0u);
}

TEST(RobotModel, DimensionsAndRangesFromTheReference) {
  const RobotModel m = load_robot_model(kPath);
  EXPECT_NEAR(m.dims.shoulder_height, 0.300, 1e-12);
  EXPECT_NEAR(m.dims.upper_arm, 0.250, 1e-12);
  EXPECT_NEAR(m.dims.forearm, 0.160, 1e-12);
  EXPECT_NEAR(m.dims.wrist_to_flange, 0.072, 1e-12);
  EXPECT_NEAR(m.dims.tool_length, 0.110, 1e-12);
  EXPECT_NEAR(m.dims.wrist_to_tcp(), 0.182, 1e-12);
  EXPECT_NEAR(m.max_opening, 0.060, 1e-12);
  const double lo[] = {-150, -30, -110, -90, -180}, hi[] = {150, 100, 0, 90, 180};
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_NEAR(m.lower[j], deg_to_rad(lo[j]), 1e-12);
    EXPECT_NEAR(m.upper[j], deg_to_rad(hi[j]), 1e-12);
  }
}

TEST(RobotModel, ToolLengthOverrideMovesTheFingers) {
  const RobotModel a = load_robot_model("rv-m1");
  const RobotModel b = load_robot_model("rv-m1", 0.150);
  EXPECT_NEAR(b.dims.tool_length, 0.150, 1e-12);
  EXPECT_NEAR(b.components[7].X_PL0.translation().x() - a.components[7].X_PL0.translation().x(),
              0.040, 1e-12);
}

// Loads the shipped file, applies `edit` to its JSON and returns the error
// message (the edited file on one line: a component's errors name line 1).
std::string error_after(const std::function<void(Json&)>& edit) {
  Json j = load_json_file(kPath);
  edit(j);
  return test::input_error_of([&] { parse_robot_model(j.dump(), "edited.json"); });
}

TEST(RobotModel, BadFilesAreRefusedWithFieldAndValue) {
  EXPECT_EQ(
      error_after([](Json& j) { j["components"][3]["geometry"][0]["size"][1] = -5; }),
      "edited.json:1: components[3].geometry[0].size: box sizes must be positive, got -5.000000");
  EXPECT_EQ(error_after([](Json& j) { j["components"][2]["colour"] = 1; }),
            "edited.json:1: components[2].colour: unknown field");
  EXPECT_EQ(error_after([](Json& j) { j["units"]["length"] = "inch"; }),
            "edited.json: units.length: unsupported unit \"inch\", expected \"mm\"");
  EXPECT_EQ(error_after([](Json& j) { j["components"][4]["parent"] = "elbow"; }),
            "edited.json:1: components[4].parent: unknown parent \"elbow\" (parents must come "
            "before children)");
  EXPECT_EQ(error_after([](Json& j) {
              j["components"][4]["joint"]["range"] = {10, -10};
            }),
            "edited.json:1: components[4].joint.range: lower limit 10.000000 must be below upper "
            "-10.000000");
  EXPECT_EQ(error_after([](Json& j) { j["components"][4]["joint"]["name"] = "J2"; }),
            "edited.json:1: components[4].joint.name: joint J2 appears twice");
  EXPECT_EQ(error_after([](Json& j) {
              j["components"][5]["origin"]["xyz"] = {160, 0, 5};
            }),
            "edited.json: components: not the RV-M1 kinematic structure: J4 must lie straight "
            "out along the arm from J3, offset (0, 160, 5) mm");
  EXPECT_EQ(error_after([](Json& j) {
              j["components"][1]["joint"]["axis"] = {0, 1, 0};
            }),
            "edited.json: components: not the RV-M1 kinematic structure: J1 must turn about -Z "
            "(positive clockwise seen from above, as the drive unit)");
  EXPECT_EQ(error_after([](Json& j) { j["gripper"]["max_opening"] = "wide"; }),
            "edited.json: gripper.max_opening: expected a number, got \"wide\"");
  EXPECT_EQ(error_after([](Json& j) { j["format"] = "urdf"; }),
            "edited.json: format: expected \"vdt-robot\"");
}

// The earlier files of rv-m1.json, as they were shipped (tests/data/robot).
std::string earlier_file(int version) {
  return std::string(VDT_TEST_DATA_DIR) + "/robot/rv-m1.v" + std::to_string(version) + ".json";
}

// Two models are the same description: every field a load fills, bit for bit.
void expect_same_model(const RobotModel& a, const RobotModel& b) {
  EXPECT_EQ(a.name, b.name);
  ASSERT_EQ(a.components.size(), b.components.size());
  for (size_t i = 0; i < a.components.size(); ++i) {
    const Component& ca = a.components[i];
    const Component& cb = b.components[i];
    EXPECT_EQ(ca.name, cb.name);
    EXPECT_EQ(ca.parent, cb.parent);
    EXPECT_EQ(ca.joint, cb.joint);
    EXPECT_EQ(ca.joint_index, cb.joint_index);
    EXPECT_TRUE(ca.axis.isApprox(cb.axis, 0)) << ca.name;
    EXPECT_TRUE(ca.X_PL0.isApprox(cb.X_PL0, 0)) << ca.name;
    ASSERT_EQ(ca.geometry.size(), cb.geometry.size()) << ca.name;
    for (size_t g = 0; g < ca.geometry.size(); ++g) {
      EXPECT_EQ(ca.geometry[g].size, cb.geometry[g].size) << ca.name;
      EXPECT_EQ(ca.geometry[g].radius, cb.geometry[g].radius) << ca.name;
      EXPECT_TRUE(ca.geometry[g].X_LG.isApprox(cb.geometry[g].X_LG, 0)) << ca.name;
    }
    EXPECT_EQ(ca.color, cb.color) << ca.name;
  }
  EXPECT_EQ(a.dims.shoulder_height, b.dims.shoulder_height);
  EXPECT_EQ(a.dims.upper_arm, b.dims.upper_arm);
  EXPECT_EQ(a.dims.forearm, b.dims.forearm);
  EXPECT_EQ(a.dims.wrist_to_flange, b.dims.wrist_to_flange);
  EXPECT_EQ(a.dims.tool_length, b.dims.tool_length);
  EXPECT_EQ(a.joint_names, b.joint_names);
  for (int j = 0; j < a.dof(); ++j) {
    EXPECT_EQ(a.lower[j], b.lower[j]);
    EXPECT_EQ(a.upper[j], b.upper[j]);
    EXPECT_EQ(a.joint_speed[j], b.joint_speed[j]) << j;
  }
  EXPECT_EQ(a.max_opening, b.max_opening);
  EXPECT_EQ(a.finger_speed, b.finger_speed);
  EXPECT_EQ(a.go_time, b.go_time);
  EXPECT_EQ(a.grip_force, b.grip_force);
  EXPECT_EQ(a.hand_index, b.hand_index);
  EXPECT_EQ(a.finger_index, b.finger_index);
}

TEST(RobotModel, VersionThreeGivesTheSpeedsAndGoTime) {
  const RobotModel m = load_robot_model("rv-m1");
  const double speed_deg_s[] = {120, 72, 109, 100, 163};
  for (int j = 0; j < kNumJoints; ++j)
    EXPECT_EQ(m.joint_speed[j], deg_to_rad(speed_deg_s[j])) << j;
  EXPECT_EQ(m.finger_speed, 0.040);
  EXPECT_EQ(m.go_time, 0.4);
}

// Versions 1 and 2 convert to the model of version 3 (the converter fills in
// the speeds and GO's time they meant), so version 3 lists their hashes as
// the same description, and a program taught with them does not warn.
TEST(RobotModel, EarlierVersionsConvertToTheSameModel) {
  const RobotModel now = load_robot_model("rv-m1");
  for (int version : {1, 2}) {
    SCOPED_TRACE(version);
    const RobotModel old = load_robot_model(earlier_file(version));
    expect_same_model(old, now);
    EXPECT_NE(old.content_hash, now.content_hash);
    EXPECT_TRUE(now.same_description(old.content_hash));
    EXPECT_TRUE(old.equivalent_hashes.empty());
  }
  EXPECT_TRUE(now.same_description(now.content_hash));
  EXPECT_FALSE(now.same_description("fnv1a64:0000000000000000"));
  // Every hash the file claims is one of those earlier files.
  for (const std::string& hash : now.equivalent_hashes)
    EXPECT_TRUE(hash == load_robot_model(earlier_file(1)).content_hash ||
                hash == load_robot_model(earlier_file(2)).content_hash)
        << hash;
}

// Version 1 turned J1 counter-clockwise about +Z; read, it is the same arm.
TEST(RobotModel, Version1IsReadWithJ1Reversed) {
  const RobotModel v1 = load_robot_model(earlier_file(1));
  EXPECT_TRUE(v1.components[1].axis.isApprox(Vector3d(0, 0, -1), 1e-15));
  // Version 3 with version 1's axis is not the RV-M1's structure.
  Json j = parse_json(read_text_file(kPath), {"rv-m1.json"});
  j["components"][1]["joint"]["axis"] = {0, 0, 1};
  EXPECT_THROW(parse_robot_model(j.dump(), "v3.json"), InputError);
  // A version 2 file with version 3's fields is refused: they are unknown to it.
  j = parse_json(read_text_file(kPath), {"rv-m1.json"});
  j["version"] = 2;
  j.erase("same_model_as");
  EXPECT_EQ(test::input_error_of([&] { parse_robot_model(j.dump(), "v2.json"); }),
            "v2.json: gripper.force: unknown field");
}

// The line a component of the shipped file ends on, found by its joint's text.
int line_of_component_end(const std::string& text, const std::string& joint_text) {
  const size_t at = text.find(joint_text);
  const size_t end = text.find("]}", text.find("\"color\"", at));
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + end, '\n'));
}

TEST(RobotModel, BadSpeedsAreRefusedWithFileLineAndField) {
  const std::string text = read_text_file(kPath);
  const auto refused = [&](const std::string& from, const std::string& to) {
    std::string edited = text;
    edited.replace(edited.find(from), from.size(), to);
    return test::input_error_of([&] { parse_robot_model(edited, "rv-m1.json"); });
  };
  const int j3_line = line_of_component_end(text, "\"max_speed\": 109");
  EXPECT_EQ(refused("\"max_speed\": 109", "\"max_speed\": -109"),
            "rv-m1.json:" + std::to_string(j3_line) +
                ": components[4].joint.max_speed: expected a positive number, got -109");
  EXPECT_EQ(refused(", \"max_speed\": 109", ""),
            "rv-m1.json:" + std::to_string(j3_line) +
                ": components[4].joint.max_speed: missing required field");
  EXPECT_EQ(refused("\"speed\": 40", "\"speed\": 0"),
            "rv-m1.json: gripper.speed: expected a positive number, got 0");
  EXPECT_EQ(refused("\"go_time\": 0.4", "\"go_time\": \"soon\""),
            "rv-m1.json: gripper.go_time: expected a number, got \"soon\"");
  EXPECT_EQ(refused("\"fnv1a64:07a45b01e3cd1d41\"", "7"),
            "rv-m1.json: same_model_as[0]: expected a content hash \"fnv1a64:...\", got 7");
}

TEST(RobotModel, MissingFileNamesThePath) {
  try {
    load_robot_model("/no-such-dir/robot.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/no-such-dir/robot.json"), std::string::npos);
  }
  try {
    load_robot_model("no-such-robot");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown robot \"no-such-robot\" (bundled: \"rv-m1\""),
              std::string::npos)
        << e.what();
  }
}

// Issue 18, defect 10: a name read from a file is never opened as a path.
TEST(RobotModel, BundledNamesAreNeverPaths) {
  EXPECT_EQ(load_bundled_robot_model("rv-m1").name, "rv-m1");
  for (const char* name : {"../robots/rv-m1", "robots/rv-m1", "/etc/passwd", "rv-m1.json", ""})
    EXPECT_THROW(load_bundled_robot_model(name), InputError) << name;
}

}  // namespace
}  // namespace vdt
