// A pick and place taught with each public arm of tests/data/robots (issue
// 26 item 7): the virtual operator teaches the scene's on_top_of task on a
// UR5, a Panda (7 axes, its own fingers) and a Kinova JACO2 (the default
// gripper); the program verifies geometrically and on MuJoCo with the goal
// met, and exports as a joint trajectory (csv, json) and, for the 6-axis arms,
// as URScript; MOVEMASTER is the RV-M1's only.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"
#include "vdt/core/json_reader.hpp"

namespace vdt {
namespace {

struct Arm {
  const char* urdf;    // under tests/data/robots
  const char* tool;    // the tool link named in the scene ("" for the default rule)
  const char* joints;  // the scene's start [deg]
  bool urscript;       // six revolute joints
};

constexpr Arm kArms[] = {
    // The UR5 names tool0 (REP 199's flange frame), its default tool link
    // too; the Panda and the Kinova take their default (docs/robots.md).
    {"ur5_description/urdf/ur5.urdf", "tool0", "[0, -90, 90, -90, -90, 0]", true},
    {"panda/urdf/panda.urdf", "", "[0, -45, 0, -135, 0, 90, 45]", false},
    {"kinova/kinova.urdf", "", "[275, 175, 78, 243, 83, 75]", true},
};

// A cube to put on a plate, in reach of each arm.
std::string write_scene(const test::TempDir& dir, const Arm& arm) {
  const std::string path = dir.file("scene.json");
  std::ofstream(path) << R"({"format": "vdt-scene", "version": 3,
    "units": {"length": "mm", "angle": "deg"},
    "robot": {"urdf": ")" << VDT_TEST_DATA_DIR << "/robots/" << arm.urdf
                      << R"(", "tool_link": ")" << arm.tool << R"(", "joints": )" << arm.joints
                      << R"(},
    "objects": [
      {"name": "cube", "shape": "box", "size": [30, 30, 30], "position": [450, 100, 0], "movable": true},
      {"name": "plate", "shape": "box", "size": [100, 100, 20], "position": [400, -200, 0]}],
    "goals": [{"type": "on_top_of", "object": "cube", "support": "plate", "tolerance": 5}]})";
  return path;
}

Json run_json(const std::string& args, const test::TempDir& dir, int code = 0) {
  const test::CliRun r = test::run_vdt(args, dir.path());
  EXPECT_EQ(r.code, code) << args << "\n" << r.err;
  return r.code == 0 ? parse_json(r.out, {"stdout"}) : Json();
}

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);)
    out.push_back(line);
  return out;
}

Json read_json(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return parse_json(text.str(), {path});
}

TEST(AnyArmCli, APickAndPlaceTaughtWithEachArmVerifiesAlsoOnMujocoAndExports) {
  for (const Arm& arm : kArms) {
    SCOPED_TRACE(arm.urdf);
    test::TempDir dir;
    const std::string scene = write_scene(dir, arm);
    run_json("operator --scene " + scene + " --seed 1 -o " + dir.file("trace.jsonl"), dir);
    const Json taught = run_json("teach --scene " + scene + " --input " + dir.file("trace.jsonl") +
                                     " --filter --out " + dir.file("taught.json"),
                                 dir);
    ASSERT_TRUE(taught.is_object());
    EXPECT_EQ(taught["grasps"], 1);
    EXPECT_TRUE(taught["goals"][0]["met"].get<bool>()) << taught["goals"].dump();
    run_json("refine " + dir.file("taught.json") + " -o " + dir.file("prog.json"), dir);
    const Json geometric = run_json("verify " + dir.file("prog.json"), dir);
    EXPECT_TRUE(geometric["ok"].get<bool>()) << geometric["problems"].dump();
    const Json physical = run_json("verify " + dir.file("prog.json") + " --physics", dir);
    EXPECT_TRUE(physical["ok"].get<bool>()) << physical["problems"].dump();
    EXPECT_TRUE(physical["goals"][0]["met"].get<bool>()) << physical["goals"].dump();

    const Json program = read_json(dir.file("prog.json"));
    const size_t points = program["waypoints"].size();
    const size_t dof = program["waypoints"][0]["joints"].size();
    EXPECT_EQ(program["version"], 4);
    EXPECT_EQ(program["waypoints"][0]["tcp"]["quaternion"].size(), 4u);

    // csv: t_s and the joint names, then one row a waypoint, times rising.
    run_json("export " + dir.file("prog.json") + " --format csv -o " + dir.file("out.csv"), dir);
    const std::vector<std::string> rows = lines_of(dir.file("out.csv"));
    ASSERT_EQ(rows.size(), points + 1);
    EXPECT_EQ(rows[0].rfind("t_s,", 0), 0u) << rows[0];
    EXPECT_EQ(static_cast<size_t>(std::count(rows[0].begin(), rows[0].end(), ',')), dof);
    double last = -1;
    for (size_t i = 1; i < rows.size(); ++i) {
      const double t = std::stod(rows[i].substr(0, rows[i].find(',')));
      EXPECT_GE(t, last) << "row " << i;
      last = t;
    }
    EXPECT_GT(last, 0);
    // json: the same points.
    run_json("export " + dir.file("prog.json") + " --format json -o " + dir.file("out.traj.json"),
             dir);
    const Json traj = read_json(dir.file("out.traj.json"));
    EXPECT_EQ(traj["format"], "vdt-joint-trajectory");
    EXPECT_EQ(traj["points"].size(), points);
    EXPECT_EQ(traj["joint_names"].size(), dof);
    // urscript: one movej / movel a waypoint, the hooks at the events.
    run_json("export " + dir.file("prog.json") + " --format urscript -o " + dir.file("out.script"),
             dir, arm.urscript ? 0 : 2);
    if (arm.urscript) {
      size_t moves = 0, closes = 0, opens = 0;
      for (const std::string& line : lines_of(dir.file("out.script"))) {
        moves += line.find("  movej(") == 0 || line.find("  movel(") == 0;
        closes += line.find("  vdt_gripper_close(") == 0;
        opens += line.find("  vdt_gripper_open()") == 0;
      }
      EXPECT_EQ(moves, points);
      EXPECT_EQ(closes, 1u);
      EXPECT_EQ(opens, 1u);
    }
    run_json("export " + dir.file("prog.json") + " --format movemaster -o " + dir.file("out.mm"),
             dir, 2);
    // The drive unit's emulator is the RV-M1's.
    run_json("drive-unit --scene " + scene + " --tcp 0", dir, 2);
  }
}

}  // namespace
}  // namespace vdt
