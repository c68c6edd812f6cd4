// Every JSON example of docs/ is read out of the docs files (so that the test
// follows whatever they say) and run: scenes, programs, trace headers and
// samples, stream datagrams, the page's landmark messages and the printed
// outputs parse with vdt's own readers and hold what the text says of them.
// The window's script examples are run by test_gui (script_test).

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "support/cli_runner.hpp"
#include "support/docs_examples.hpp"
#include "support/temp_dir.hpp"
#include "vdt/core/error.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/core/units.hpp"
#include "vdt/hand/landmarks.hpp"
#include "vdt/hand/stream.hpp"
#include "vdt/hand/trace.hpp"
#include "vdt/program/program_io.hpp"
#include "vdt/robot/urdf_reader.hpp"
#include "vdt/sim/checks.hpp"
#include "vdt/world/collision.hpp"
#include "vdt/world/scene.hpp"

namespace vdt {
namespace {

using test::DocExample;

// The example's JSON documents: the whole block as one, or (JSON Lines) one
// a line; none when it is neither.
std::vector<Json> documents(const DocExample& example) {
  try {
    return {parse_json(example.text, {example.where()})};
  } catch (const InputError&) {
  }
  std::vector<Json> lines;
  std::istringstream in(example.text);
  std::string line;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t") != std::string::npos)
      lines.push_back(parse_json(line, {example.where()}));
  return lines;
}

// A scene of any arm's URDF (version 3, robots.md): read as if it lay in
// tests/data/robots, beside the arms' folders its "urdf" names; its robot
// loads at its starting joints and its goal is not met at the start.
void check_urdf_scene(const DocExample& example, const Json& json) {
  const Scene scene = parse_scene(json, std::string(VDT_TEST_DATA_DIR) + "/robots/" + example.file);
  EXPECT_EQ(json["version"], 3) << example.where() << ": a URDF needs version 3";
  const RobotModel robot = load_scene_robot(scene);
  EXPECT_EQ(robot.dof(), static_cast<int>(json["robot"]["joints"].size())) << example.where();
  const CollisionWorld world(robot, scene.objects);
  for (const GoalResult& goal : check_goals(scene, world))
    EXPECT_FALSE(goal.met) << example.where() << ": met at the start";
}

// A scene loads; the scene file's example holds what its text says.
void check_scene(const DocExample& example, const Json& json) {
  if (json.contains("robot") && json["robot"].contains("urdf"))
    return check_urdf_scene(example, json);
  const Scene scene = parse_scene(json, example.where());
  if (example.file != "scene.md")
    return;
  EXPECT_EQ(json["version"], 2) << example.where() << ": the version written";
  EXPECT_EQ(scene.objects.size(), 2u) << example.where();
  ASSERT_EQ(scene.goals.size(), 1u) << example.where();
  const RobotModel robot = load_scene_robot(scene);
  const CollisionWorld world(robot, scene.objects);
  EXPECT_FALSE(check_goals(scene, world).at(0).met) << example.where() << ": met at the start";
}

// A program loads, and is written back in the example's own layout (the
// text says writing is deterministic, one waypoint or event per line).
void check_program(const DocExample& example, const Json& json) {
  const Program program = program_from_json(json, example.where());
  EXPECT_FALSE(program.waypoints.empty()) << example.where();
  const test::TempDir dir;
  const std::string path = dir.file("program.json");
  save_program(path, program);
  EXPECT_EQ(read_text_file(path), example.text)
      << example.where() << ": the example is not what vdt writes for it";
}

// A sample line (trace or stream): t, the palm in mm and the keys as read.
void check_sample(const DocExample& example, const Json& json) {
  const std::string line = json.dump();
  const hand::StreamMessage m = hand::parse_stream_message(line);
  ASSERT_EQ(m.kind, hand::StreamMessage::Kind::Sample) << example.where() << ": " << m.detail;
  if (json.contains("token")) {
    EXPECT_EQ(m.token, json["token"].get<std::string>()) << example.where();
  } else {
    const hand::HandSample s = hand::parse_trace_sample(line, {example.where()});
    EXPECT_EQ(s.t, m.sample.t);
  }
  EXPECT_EQ(m.sample.t, json["t"].get<double>()) << example.where();
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(m_to_mm(m.sample.X_WP.translation()[i]), json["palm"]["position"][i].get<double>(),
                1e-9)
        << example.where();
  const Json keys = json.value("keys", Json::array());
  const auto pressed = [&](const char* key) {
    return std::find(keys.begin(), keys.end(), key) != keys.end();
  };
  EXPECT_EQ(m.sample.grip_close, pressed("grip_close")) << example.where();
  EXPECT_EQ(m.sample.grip_open, pressed("grip_open")) << example.where();
}

// `vdt render`'s printed line: the same keys as vdt prints, and its size and view.
void check_render_output(const DocExample& example, const Json& json) {
  const test::TempDir dir;
  const std::string scene = std::string(VDT_SOURCE_DATA_DIR) + "/../scenes/pick_and_place.json";
  const test::CliRun run = test::run_vdt(
      "render --scene " + scene + " -o " + dir.file(json["output"].get<std::string>()), dir.path());
  ASSERT_EQ(run.code, 0) << run.err;
  const Json printed = Json::parse(run.out);
  std::vector<std::string> keys, printed_keys;
  for (const auto& [k, v] : json.items())
    keys.push_back(k);
  for (const auto& [k, v] : printed.items())
    printed_keys.push_back(k);
  EXPECT_EQ(keys, printed_keys) << example.where();
  EXPECT_EQ(printed["width"], json["width"]) << example.where();
  EXPECT_EQ(printed["height"], json["height"]) << example.where();
  EXPECT_EQ(printed["camera"]["view"], json["camera"]["view"]) << example.where();
}

// The messages vdt sends the browser page: their fields are checked against
// a live vdt's by browser_docs_test (BrowserDocs.VdtsMessagesHaveTheFieldsOfTheirExamples).
bool is_message_to_page(const Json& json) {
  static const std::set<std::string> kToPage = {"status", "ack", "scene", "state", "verify", "answer"};
  return json["type"].is_string() && kToPage.count(json["type"].get<std::string>()) > 0;
}

// robots.md's side file: read beside a copy of the UR5's URDF, it sets what it says.
void check_arm_side_file(const DocExample& example, const Json& json) {
  const test::TempDir dir;
  const std::filesystem::path ur5 = std::string(VDT_TEST_DATA_DIR) + "/robots/ur5_description";
  std::filesystem::copy(ur5, dir.path() / "ur5_description", std::filesystem::copy_options::recursive);
  const std::string urdf = (dir.path() / "ur5_description/urdf/ur5.urdf").string();
  std::ofstream(dir.path() / "ur5_description/urdf/ur5.vdt.json") << json.dump();
  const ArmDescription arm = load_urdf_arm(urdf);
  EXPECT_EQ(arm.links[arm.tool_link].name, json["tool_link"]) << example.where();
  EXPECT_NEAR(arm.gripper.stroke, mm_to_m(json["gripper"]["stroke"].get<double>()), 1e-12) << example.where();
  EXPECT_NEAR(arm.joints[arm.chain[0]].max_speed, deg_to_rad(json["joint_speeds"][0].get<double>()), 1e-12)
      << example.where();
  EXPECT_TRUE(arm.contact_allowed(arm.find_link(json["allowed_contacts"][0][0]),
                                  arm.find_link(json["allowed_contacts"][0][1])))
      << example.where();
}

// What kind of example a document is, and its check; false when none fits.
bool check_document(const DocExample& example, const Json& json) {
  const std::string format = json.is_object() ? json.value("format", "") : "";
  if (format == "vdt-scene") {
    check_scene(example, json);
  } else if (format == "vdt-program") {
    check_program(example, json);
  } else if (format == "vdt-arm") {
    check_arm_side_file(example, json);
  } else if (format == "vdt-hand-trace") {
    EXPECT_EQ(hand::parse_stream_message(json.dump()).kind, hand::StreamMessage::Kind::Header)
        << example.where();
  } else if (json.contains("palm") || json.contains("valid")) {
    check_sample(example, json);
  } else if (json.contains("type") && is_message_to_page(json)) {
    // checked against vdt's own messages by browser_docs_test
  } else if (json.contains("type")) {
    const hand::LandmarkParse parsed = hand::parse_landmark_message(json.dump());
    EXPECT_TRUE(parsed.message) << example.where() << ": " << parsed.error;
  } else if (json.contains("url")) {
    EXPECT_TRUE(std::regex_match(json["url"].get<std::string>(),
                                 std::regex("https?://127\\.0\\.0\\.1:8765/\\?token=[0-9a-f]{32}")))
        << example.where();
  } else if (json.contains("output")) {
    check_render_output(example, json);
  } else if (!(json.contains("frame") && json.contains("event"))) {
    return false;  // (a window script is run by test_gui's script_test)
  }
  return true;
}

TEST(DocsExamples, EveryJsonExampleParsesAndDoesWhatTheTextSays) {
  const std::vector<DocExample> examples = test::json_examples(test::docs_dir());
  ASSERT_GE(examples.size(), 8u) << "the docs' examples were not found in " << test::docs_dir();
  std::set<std::string> kinds;
  for (const DocExample& example : examples) {
    SCOPED_TRACE(example.where());
    std::vector<Json> docs;
    try {
      docs = documents(example);
    } catch (const InputError& e) {
      ADD_FAILURE() << example.where() << ": not JSON: " << e.what();
      continue;
    }
    EXPECT_FALSE(docs.empty()) << example.where() << ": an empty example";
    for (const Json& json : docs) {
      try {
        EXPECT_TRUE(check_document(example, json))
            << example.where() << ": an example that no check knows: " << json.dump();
      } catch (const InputError& e) {
        ADD_FAILURE() << example.where() << ": refused: " << e.what();
      }
      if (json.is_object())
        kinds.insert(json.value("format", json.contains("type") ? "landmarks" : "other"));
    }
  }
  // The kinds the issue names are all there.
  for (const char* kind : {"vdt-scene", "vdt-program", "vdt-hand-trace", "landmarks"})
    EXPECT_TRUE(kinds.count(kind)) << "no " << kind << " example in docs/";
}

// The reader of the examples finds exactly the json fences.
TEST(DocsExamples, TheReaderTakesOnlyJsonFences) {
  const test::TempDir dir;
  std::ofstream(dir.file("a.md")) << "text\n```json\n{\"a\": 1}\n```\n```sh\nls\n```\n"
                                     "```json\n{\"b\": 2}\n{\"c\": 3}\n```\n";
  const std::vector<DocExample> examples = test::json_examples(dir.path());
  ASSERT_EQ(examples.size(), 2u);
  EXPECT_EQ(examples[0].where(), "a.md:3");
  EXPECT_EQ(examples[0].text, "{\"a\": 1}\n");
  EXPECT_EQ(examples[1].text, "{\"b\": 2}\n{\"c\": 3}\n");
}

}  // namespace
}  // namespace vdt
