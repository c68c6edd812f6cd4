// The cases issue 24 found passing unseen, each a held part lowered into a
// fixed solid: a cylinder (radius 14.25 mm) 24 mm into a solid 80 x 80 x 60
// mm box, a 30 mm square peg into a 29 mm round hole, a 29.2 mm peg into a
// 29.0 mm hole, and a cylinder 15 mm off the hole's axis set down inside the
// block, the hand still holding it at the end. `vdt verify` fails with the
// collision and its depth, `vdt render --time end` lists it, the drive-unit emulator stops in its error mode,
// and a 28.5 mm peg on the hole's axis passes all three.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "support/cli_runner.hpp"
#include "support/program_builder.hpp"
#include "support/scene_builder.hpp"
#include "support/temp_dir.hpp"
#include "vdt/core/units.hpp"
#include "vdt/driveunit/emulator.hpp"
#include "vdt/movemaster/export.hpp"
#include "vdt/program/program_io.hpp"

namespace vdt {
namespace {

using test::ProgramBuilder;

// The part's start and the solid's place [mm]; the tool 12 mm over the
// part's bottom at the grasp, carrying at 150 mm (as physics_test's).
const Vector3d kPartAt(0, 260, 0);
const Vector3d kSolidAt(0, 350, 0);
constexpr double kGraspHeight = 0.012;
constexpr double kCarryHeight = 0.15;

struct Case {
  std::string name;
  Json part;             // the movable part, at kPartAt
  Json solid;            // the fixed solid, at kSolidAt (moved by `offset_mm` below)
  double bottom_mm = 0;  // where the part's bottom is lowered to, over the table (10
                         // mm into the 60 mm block keeps the fingertips above it)
  double offset_mm = 0;  // the part's axis off the solid's centre, along x
  double depth_mm = 0;   // the collision's expected depth (0: none; < 0: at least -depth_mm)
};

Json block() { return test::block_with_hole_json("solid", {80, 80, 60}, 14.5, 40, kSolidAt, false); }

std::vector<Case> cases() {
  return {
      {"cylinder sunk 24 mm in a solid box", test::cylinder_json("part", 14.25, 40, kPartAt, true),
       test::box_json("solid", {80, 80, 60}, kSolidAt, false), 60 - 24, 0, 24},
      {"30 mm square peg into a 29 mm hole", test::box_json("part", {30, 30, 40}, kPartAt, true),
       block(), 50, 0, -0.5},
      {"29.2 mm peg into a 29.0 mm hole", test::cylinder_json("part", 14.6, 40, kPartAt, true),
       block(), 50, 0, 0.1},
      {"cylinder 15 mm off the hole's axis, inside the block",
       test::cylinder_json("part", 14.25, 40, kPartAt, true), block(), 20, 15, -5},
      {"28.5 mm peg on the hole's axis", test::cylinder_json("part", 14.25, 40, kPartAt, true),
       block(), 50, 0, 0},
  };
}

class IssueCases : public ::testing::Test {
 protected:
  void SetUp() override { robot = load_robot_model("rv-m1", 0.110); }

  // The case's scene and program (pick the part and lower it where the
  // case says, still holding it at the end), written to the temporary folder.
  void write(const Case& c) {
    const Json scene = test::scene_json_pointing_down_at(Vector3d(0, 0.25, kCarryHeight),
                                                         Json::array({c.part, c.solid}));
    scene_path = dir.file("scene.json");
    std::ofstream(scene_path) << scene.dump(2);
    ProgramBuilder b(robot, scene);
    const double down = -ProgramBuilder::kHalfTurn;
    const Vector3d grasp = kPartAt / 1000 + Vector3d(0, 0, kGraspHeight);
    const Vector3d low = (kSolidAt + Vector3d(c.offset_mm, 0, c.bottom_mm)) / 1000 +
                         Vector3d(0, 0, kGraspHeight);
    const auto above = [](const Vector3d& p) { return Vector3d(p.x(), p.y(), kCarryHeight); };
    b.to(above(grasp)).to(grasp, down, 0, Motion::Straight).close("part");
    b.to(above(grasp), down, 0, Motion::Straight);
    b.to(above(low)).to(low, down, 0, Motion::Straight);
    program = b.program();
    program_path = dir.file("program.json");
    save_program(program_path, program);
  }

  RobotModel robot;
  test::TempDir dir;
  std::string scene_path, program_path;
  Program program;
};

// The deepest collision of `part` with `solid` in a list of problems or
// render marks [mm]; 0 when none.
double deepest(const Json& list, const std::string& depth_field) {
  double worst = 0;
  for (const Json& p : list) {
    if (p.contains("kind") && p["kind"] != "collision")
      continue;
    const Json& parts = p["parts"];
    const bool pair = (parts[0] == "part" && parts[1] == "solid") ||
                      (parts[0] == "solid" && parts[1] == "part");
    if (pair && p.contains(depth_field))
      worst = std::max(worst, p[depth_field].get<double>());
    else if (pair)
      worst = std::max(worst, 1e-3);
  }
  return worst;
}

void expect_depth(double found_mm, const Case& c, const std::string& who) {
  if (c.depth_mm == 0) {
    EXPECT_EQ(found_mm, 0.0) << c.name << ": " << who;
  } else if (c.depth_mm < 0) {
    EXPECT_GT(found_mm, -c.depth_mm) << c.name << ": " << who;
  } else {
    EXPECT_NEAR(found_mm, c.depth_mm, std::min(0.05, 0.05 * c.depth_mm)) << c.name << ": " << who;
  }
}

TEST_F(IssueCases, VerifyFailsWithTheCollisionAndItsDepth) {
  for (const Case& c : cases()) {
    write(c);
    const test::CliRun r =
        test::run_vdt("verify " + program_path + " --scene " + scene_path, dir.path());
    const Json out = Json::parse(r.out, nullptr, false);
    ASSERT_TRUE(out.is_object()) << c.name << ": " << r.out << r.err;
    expect_depth(deepest(out["problems"], "penetration_mm"), c, "vdt verify " + r.out);
    EXPECT_EQ(r.code, c.depth_mm != 0 ? 1 : 0) << c.name << ": " << r.out;
  }
}

TEST_F(IssueCases, RenderAtTheEndListsTheCollision) {
  for (const Case& c : cases()) {
    write(c);
    const test::CliRun r = test::run_vdt("render --scene " + scene_path + " --program " +
                                             program_path + " --time end --size 160x120 -o " +
                                             dir.file("end.png"),
                                         dir.path());
    ASSERT_EQ(r.code, 0) << c.name << ": " << r.err;
    const Json out = Json::parse(r.out, nullptr, false);
    ASSERT_TRUE(out.is_object()) << r.out;
    const double found = deepest(out["collisions"], "penetration_mm");
    if (c.depth_mm == 0) {
      EXPECT_EQ(found, 0.0) << c.name << ": " << r.out;
    } else {
      EXPECT_GT(found, 0.0) << c.name << ": " << r.out;
    }
  }
}

TEST_F(IssueCases, TheEmulatorStopsInItsErrorMode) {
  for (const Case& c : cases()) {
    write(c);
    const ExportResult exported = export_program(program, robot);
    ASSERT_TRUE(exported.ok()) << exported.failure;
    Emulator unit(robot, load_scene(scene_path));
    std::istringstream lines(exported.text);
    for (std::string line; std::getline(lines, line);)
      unit.handle_line(line, nullptr);
    EXPECT_EQ(unit.error_state() != 0, c.depth_mm != 0) << c.name;
  }
}

}  // namespace
}  // namespace vdt
