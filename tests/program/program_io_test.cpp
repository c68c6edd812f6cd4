#include "vdt/program/program_io.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "support/input_error.hpp"
#include "test_programs.hpp"
#include "vdt/core/json_reader.hpp"

namespace vdt {
namespace {

using test::pick_and_place;
using test::read_text;
using test::temp_path;
using test::write_text;

class ProgramIo : public ::testing::Test {
 protected:
  RobotModel model = load_robot_model("rv-m1");

  // Loads `text` from a file called prog.json and returns the error message.
  std::string load_error(const std::string& text) {
    const std::string path = temp_path("prog.json");
    write_text(path, text);
    return test::input_error_of([&] { load_program(path); }, "(no error)");
  }

  // The pick-and-place program's JSON text with `from` replaced by `to` once.
  std::string mutated(const std::string& from, const std::string& to) {
    std::string text = program_to_json(pick_and_place(model)).dump();
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    if (pos != std::string::npos)
      text.replace(pos, from.size(), to);
    return text;
  }
};

TEST_F(ProgramIo, SaveLoadSaveIsByteIdentical) {
  const Program p = pick_and_place(model);
  const std::string a = temp_path("a.json"), b = temp_path("b.json");
  save_program(a, p);
  const Program loaded = load_program(a);
  save_program(b, loaded);
  EXPECT_EQ(read_text(a), read_text(b));

  // Every field survives.
  ASSERT_EQ(loaded.waypoints.size(), p.waypoints.size());
  EXPECT_EQ(loaded.robot_name, p.robot_name);
  EXPECT_EQ(loaded.robot_hash, p.robot_hash);
  EXPECT_DOUBLE_EQ(loaded.tool_length, p.tool_length);
  EXPECT_EQ(loaded.source, p.source);
  EXPECT_EQ(loaded.scene, p.scene);
  for (size_t i = 0; i < p.waypoints.size(); ++i) {
    const Waypoint &w0 = p.waypoints[i], &w1 = loaded.waypoints[i];
    for (int j = 0; j < kNumJoints; ++j)
      EXPECT_NEAR(w0.q[j], w1.q[j], 1e-12);
    EXPECT_NEAR((w0.pose.p_WT - w1.pose.p_WT).norm(), 0, 1e-12);
    EXPECT_NEAR(w0.t, w1.t, 1e-9);
    EXPECT_NEAR(w0.opening, w1.opening, 1e-12);
    EXPECT_EQ(w0.held, w1.held);
    EXPECT_EQ(w0.motion, w1.motion);
  }
  ASSERT_EQ(loaded.events.size(), 2u);
  EXPECT_EQ(loaded.events[1].waypoint, 4);
  EXPECT_EQ(loaded.events[1].action, GripperAction::Open);
  EXPECT_EQ(loaded.events[0].object, "cube");
}

// Random joints with full double precision: they come back to 1e-12 rad and
// the second save matches the first byte for byte.
TEST_F(ProgramIo, RandomJointsRoundTrip) {
  std::mt19937_64 rng(11);
  Program p = pick_and_place(model);
  p.waypoints.clear();
  p.events.clear();
  for (int i = 0; i < 500; ++i) {
    Joints q;
    for (int j = 0; j < kNumJoints; ++j)
      q[j] = std::uniform_real_distribution<double>(model.lower[j], model.upper[j])(rng);
    p.waypoints.push_back(test::make_waypoint(model, 0.001 * i, q, 12.3456789, "", Motion::Joint));
  }
  const std::string a = temp_path("r1.json"), b = temp_path("r2.json");
  save_program(a, p);
  const Program loaded = load_program(a);
  save_program(b, loaded);
  EXPECT_EQ(read_text(a), read_text(b));
  for (size_t i = 0; i < p.waypoints.size(); ++i)
    for (int j = 0; j < kNumJoints; ++j)
      EXPECT_NEAR(p.waypoints[i].q[j], loaded.waypoints[i].q[j], 1e-12);
}

TEST_F(ProgramIo, SameProgramSameBytes) {
  const std::string a = temp_path("d1.json"), b = temp_path("d2.json");
  save_program(a, pick_and_place(model));
  save_program(b, pick_and_place(model));
  EXPECT_EQ(read_text(a), read_text(b));
}

TEST_F(ProgramIo, GoldenProgramFile) {
  const std::string out = temp_path("golden_program.json");
  save_program(out, pick_and_place(model));
  const std::string golden = test::data_path("program.golden");
  if (std::getenv("VDT_UPDATE_GOLDEN"))
    write_text(golden, read_text(out));
  EXPECT_EQ(read_text(out), read_text(golden)) << "regenerate with VDT_UPDATE_GOLDEN=1";
}

// The version-1 file of the same program (J1 counter-clockwise, written
// before J1 took the drive unit's sense) reads as today's program: J1 negated,
// the poses unchanged.
TEST_F(ProgramIo, Version1FileIsConverted) {
  const Program v1 = load_program(test::data_path("program_v1.golden"));
  const Program now = pick_and_place(model);
  ASSERT_EQ(v1.waypoints.size(), now.waypoints.size());
  for (size_t i = 0; i < now.waypoints.size(); ++i) {
    for (int j = 0; j < kNumJoints; ++j)
      EXPECT_NEAR(v1.waypoints[i].q[j], now.waypoints[i].q[j], 1e-12) << i << " J" << j + 1;
    EXPECT_LT((v1.waypoints[i].pose.p_WT - now.waypoints[i].pose.p_WT).norm(), 1e-12);
  }
  EXPECT_EQ(v1.events.size(), now.events.size());
  // Saved again it is a version-4 file with the golden bytes, apart from the
  // robot hash (the description changed with the version).
  Program resaved = v1;
  resaved.robot_hash = now.robot_hash;
  const std::string out = temp_path("from_v1.json");
  save_program(out, resaved);
  EXPECT_EQ(read_text(out), read_text(test::data_path("program.golden")));
}

// Version 3 records GP's force on each close; a version-2 file (the same
// program before) reads with the power-on GP 10, 6, 3 on its closes and
// saves as today's golden file.
TEST_F(ProgramIo, Version2FileClosesWithThePowerOnGp) {
  const Program v2 = load_program(test::data_path("program_v2.golden"));
  ASSERT_EQ(v2.events.size(), 2u);
  EXPECT_EQ(v2.events[0].action, GripperAction::Close);
  EXPECT_EQ(v2.events[0].grip, (GripForce{10, 6, 0.3}));
  const std::string out = temp_path("from_v2.json");
  save_program(out, v2);
  EXPECT_EQ(read_text(out), read_text(test::data_path("program.golden")));
}

TEST_F(ProgramIo, AGripForceSurvivesSaveAndLoad) {
  Program p = pick_and_place(model);
  p.events[0].grip = {15, 12, 0.7};
  const std::string path = temp_path("grip.json");
  save_program(path, p);
  EXPECT_NE(read_text(path).find("\"grip\":{\"start\":15,\"retain\":12,\"time\":0.7}"),
            std::string::npos);
  EXPECT_EQ(load_program(path).events[0].grip, (GripForce{15, 12, 0.7}));
}

TEST_F(ProgramIo, FromJsonOfToJson) {
  const Program p = pick_and_place(model);
  const Program q = program_from_json(Json::parse(program_to_json(p).dump()), "mem");
  EXPECT_EQ(program_to_json(p), program_to_json(q));
}

TEST_F(ProgramIo, MalformedProgramsNameFileAndField) {
  struct Case {
    std::string text;
    std::string expected;
  };
  const Case cases[] = {
      {mutated("\"source\"", "\"extra\":1,\"source\""), "prog.json: extra: unknown field"},
      {mutated("\"vdt-program\"", "\"vdt-scene\""), "prog.json: format: expected \"vdt-program\""},
      {mutated("\"version\":4", "\"version\":5"), "prog.json: version: unsupported version 5"},
      {mutated("\"grip\":{\"start\":10", "\"grip\":{\"start\":16"),
       "prog.json:1: events[0].grip.start: force level 16 outside 0..15"},
      {mutated("\"retain\":6", "\"retain\":6.5"), "prog.json:1: events[0].grip.retain"},
      {mutated("\"time\":0.3", "\"time\":10"), "prog.json:1: events[0].grip.time"},
      {mutated("\"action\":\"open\",\"object\":\"cube\"",
               "\"action\":\"open\",\"object\":\"cube\",\"grip\":{}"),
       "prog.json:1: events[1].grip: only a close event has a grip force"},
      {mutated("\"length\":\"mm\"", "\"length\":\"m\""),
       "prog.json: units.length: unsupported unit"},
      {mutated("\"time\":\"s\"", "\"time\":\"ms\""), "prog.json: units.time"},
      {mutated("\"tool_length\":110.0", "\"tool_length\":-1"),
       "prog.json: robot.tool_length: expected a positive"},
      {mutated("\"name\":\"rv-m1\"", "\"name\":\"no-such-robot\""),
       "prog.json: robot.name: unknown robot \"no-such-robot\""},
      {mutated("\"joints\":[0,40,-80,-50,0]", "\"joints\":[0,40,-80,\"x\",0.0]"),
       "prog.json:1: waypoints[0].joints[3]: expected a number"},
      {mutated("\"joints\":[0,40,-80,-50,0]", "\"joints\":[0,40,-80,1e999,0.0]"),
       "prog.json:1: invalid JSON: number overflow"},
      {mutated("\"joints\":[0,40,-80,-50,0]", "\"joints\":[0,40,-80,-50.0]"),
       "prog.json:1: waypoints[0].joints: 4 joint values, but rv-m1 has 5"},
      {mutated("\"joints\":[0,40,-80,-50,0]", "\"joints\":[0,40,-80,-49.0,0.0]"),
       "prog.json:1: waypoints[0].tcp.quaternion: differs by 1.000000 deg"},
      {mutated("\"position\":[0,314.078221679,", "\"position\":[0.5,314.078221679,"),
       "prog.json:1: waypoints[0].tcp.position: [0.5000, 314.0782, 175.8509] mm is 0.5000 mm"},
      {mutated("\"pitch\":-90", "\"pitch\":-89.0"), "prog.json:1: waypoints[0].tcp.pitch:"},
      {mutated("\"t\":1,", "\"t\":-1,"), "prog.json: waypoints[1].t: time -1"},
      {mutated("\"motion\":\"joint\"", "\"motion\":\"fly\""),
       "prog.json:1: waypoints[0].motion: unknown value \"fly\""},
      {mutated("\"held\":null", "\"held\":\"\""), "prog.json:1: waypoints[0].held: empty name"},
      {mutated("\"opening\":30", "\"opening\":true"),
       "prog.json:1: waypoints[0].opening: expected a number"},
      {mutated("\"tcp\":{", "\"tcp\":{\"yaw\":0,"),
       "prog.json:1: waypoints[0].tcp.yaw: unknown field"},
      {mutated("\"waypoint\":4", "\"waypoint\":7"),
       "prog.json: events[1].waypoint: waypoint index 7 outside [0, 6]"},
      {mutated("\"action\":\"close\"", "\"action\":\"squeeze\""), "prog.json:1: events[0].action"},
      {mutated("\"scene\":{", "\"scene\":[{"), "invalid JSON"},
      {"{\"format\": \"vdt-program\",\n \"version\": 1,\n oops}", "prog.json:3: invalid JSON"},
  };
  for (const Case& c : cases) {
    const std::string msg = load_error(c.text);
    EXPECT_NE(msg.find(c.expected), std::string::npos)
        << "got: " << msg << "\nexpected: " << c.expected;
  }
}

// A saved program has one waypoint a line: a bad waypoint is named with its line.
TEST_F(ProgramIo, ABadWaypointIsNamedWithItsLine) {
  const std::string path = temp_path("lines.json");
  save_program(path, pick_and_place(model));
  std::istringstream in(read_text(path));
  std::string text, line;
  int number = 0, bad_line = 0, waypoint = -1;
  bool in_waypoints = false;
  while (std::getline(in, line)) {
    ++number;
    if (line.find("\"waypoints\": [") != std::string::npos)
      in_waypoints = true;
    else if (in_waypoints && ++waypoint == 3)
      if (const auto pos = line.find("\"motion\":\"joint\""); pos != std::string::npos) {
        line.replace(pos, 16, "\"motion\":\"fly\"");
        bad_line = number;
      }
    text += line + "\n";
  }
  ASSERT_GT(bad_line, 0);
  const std::string msg = load_error(text);
  EXPECT_NE(msg.find("prog.json:" + std::to_string(bad_line) + ": waypoints[3].motion"),
            std::string::npos)
      << msg;
}

TEST_F(ProgramIo, MissingFileIsAnInputError) {
  EXPECT_THROW(load_program(temp_path("does-not-exist.json")), InputError);
}

}  // namespace
}  // namespace vdt
