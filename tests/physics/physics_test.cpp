#include "vdt/physics/physics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "support/bundled_files.hpp"
#include "support/cli_runner.hpp"
#include "support/program_builder.hpp"
#include "support/scene_builder.hpp"
#include "support/test_arms.hpp"
#include "support/temp_dir.hpp"
#include "support/working_directory.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/core/units.hpp"
#include "vdt/hand/trace.hpp"
#include "vdt/physics/report.hpp"
#include "vdt/program/program_io.hpp"
#include "vdt/robot/arm_model.hpp"
#include "vdt/program/timing.hpp"
#include "vdt/teach/session.hpp"

namespace vdt {
namespace {

using test::ProgramBuilder;

// Where the arm starts, above the work area (x = 0: the jaws close along x).
const Vector3d kStart(0.0, 0.25, 0.15);
// The grasp height of a cube's tool centre point over its bottom [m]: the
// fingertips 12 mm above the table, the jaws over the cube's upper part.
constexpr double kGraspHeight = 0.012;
// Travel height for carrying [m].
constexpr double kCarryHeight = 0.15;

class Physics : public ::testing::Test {
 protected:
  void SetUp() override { robot = load_robot_model("rv-m1"); }

  Joints ik(const Vector3d& p) const { return test::joints_pointing_down_at(robot, p); }

  // Picks the part at p_from (tool position at the grasp) and lets it go with
  // the tool at p_to, then lifts the hand.
  static void pick_and_place(ProgramBuilder& b, const std::string& part, const Vector3d& p_from,
                             const Vector3d& p_to, double pitch = -ProgramBuilder::kHalfTurn) {
    const double down = -ProgramBuilder::kHalfTurn;
    // Down and up in straight lines (MS), across by joint interpolation.
    const Motion line = Motion::Straight;
    b.to({p_from.x(), p_from.y(), kCarryHeight}).to(p_from, down, 0, line).close(part);
    b.to({p_from.x(), p_from.y(), kCarryHeight}, down, 0, line);
    b.to({p_to.x(), p_to.y(), kCarryHeight}, pitch).to(p_to, pitch, 0, line).open(part);
    b.to({p_to.x(), p_to.y(), kCarryHeight}, down, 0, line);
  }

  struct Run {
    physics::PhysicsResult physical;
    VerifyReport replay;
    std::string json;
  };

  Run run(const Json& scene_json, const ProgramBuilder& b,
          const physics::PhysicsOptions& options = {}) const {
    const Scene scene = test::build_scene(scene_json);
    Run r;
    r.physical = physics::simulate(b.program(), scene, robot, options);
    r.replay = verify_program(b.program(), scene, robot);
    r.json = physics::report_to_json(r.replay, r.physical, scene).dump(2);
    return r;
  }

  static bool has(const physics::PhysicsResult& r, ProblemKind kind) {
    return std::any_of(r.problems.begin(), r.problems.end(),
                       [&](const Problem& p) { return p.kind == kind; });
  }

  // A 30 mm cube carried from the table onto `support` (a fixed box of
  // `support_size` [mm] at y = 250 mm) with its centre `offset_mm` along +y
  // from the support's centre.
  Run place_on_box(const Vector3d& support_mm, double offset_mm, bool support_movable) const {
    const Json objects =
        Json::array({test::box_json("support", support_mm, {0, 250, 0}, support_movable),
                     test::box_json("cube", {30, 30, 30}, {0, 360, 0}, true)});
    const Json sj = test::scene_json(ik(kStart), objects);
    ProgramBuilder b(robot, sj);
    const double top = support_mm.z() * 1e-3;
    pick_and_place(b, "cube", {0, 0.36, kGraspHeight},
                   {0, 0.25 + offset_mm * 1e-3, top + kGraspHeight + 0.0005});
    return run(sj, b);
  }

  RobotModel robot;
};

TEST_F(Physics, APickAndPlaceOfACubeMeetsItsGoal) {
  const Json objects = Json::array({test::box_json("cube", {30, 30, 30}, {0, 250, 0}, true)});
  const Json goals = Json::array({{{"type", "at"},
                                   {"object", "cube"},
                                   {"position", {0, 320, 0}},
                                   {"rpy", {0, 0, 0}},
                                   {"tolerance", 1},
                                   {"tolerance_deg", 1}}});
  const Json sj = test::scene_json(ik(kStart), objects, goals);
  ProgramBuilder b(robot, sj);
  pick_and_place(b, "cube", {0, 0.25, kGraspHeight}, {0, 0.32, kGraspHeight + 0.0005});
  const Run r = run(sj, b);
  EXPECT_TRUE(r.physical.ok()) << r.json;
  ASSERT_EQ(r.physical.goals.size(), 1u);
  EXPECT_TRUE(r.physical.goals[0].met) << r.json;
  EXPECT_EQ(r.physical.engine_version, 222);
  EXPECT_DOUBLE_EQ(r.physical.timestep, physics::kTimestep);
  EXPECT_NEAR(r.physical.simulated - r.physical.program_end, physics::kSettleTime, 0.01);
  EXPECT_NEAR(r.physical.bottom_height("cube"), 0.0, 0.0005);
  EXPECT_NEAR(r.physical.end_pose("cube").translation().y(), 0.32, 0.001);
  EXPECT_THROW(r.physical.object("no such"), InputError);
}

TEST_F(Physics, TheRunIsDeterministic) {
  const Run a = place_on_box({100, 100, 50}, 0, false);
  const Run b = place_on_box({100, 100, 50}, 0, false);
  ASSERT_EQ(a.physical.objects.size(), b.physical.objects.size());
  for (size_t i = 0; i < a.physical.objects.size(); ++i)
    EXPECT_TRUE(a.physical.objects[i].X_WO.isApprox(b.physical.objects[i].X_WO, 0.0));
  EXPECT_EQ(a.physical.steps, b.physical.steps);
}

TEST_F(Physics, ACubeCentred12MmPastAShelfsEdgeTipsAnd12MmInsideItStays) {
  // The shelf's edge is at y = 300 mm; the cube's centre 12 mm past it, then inside.
  const Run past = place_on_box({100, 100, 50}, 62, false);
  EXPECT_TRUE(has(past.physical, ProblemKind::Tipped)) << past.json;
  EXPECT_TRUE(past.replay.ok()) << "the kinematic replay cannot see it: " << past.json;
  const Run inside = place_on_box({100, 100, 50}, 38, false);
  EXPECT_TRUE(inside.physical.ok()) << inside.json;
}

TEST_F(Physics, ACubeReleasedOnAnotherCubesEdgeTipsAndCentredStays) {
  const Run edge = place_on_box({30, 30, 30}, 15, true);
  EXPECT_TRUE(has(edge.physical, ProblemKind::Tipped)) << edge.json;
  const Run centred = place_on_box({30, 30, 30}, 0, true);
  EXPECT_TRUE(centred.physical.ok()) << centred.json;
}

}  // namespace
}  // namespace vdt

namespace vdt {
namespace {

class PhysicsScenes : public Physics {};

TEST_F(PhysicsScenes, AStackOfThreeCubesWithin2MmOfCentrePasses) {
  const Json objects = Json::array({test::box_json("base", {30, 30, 30}, {0, 250, 0}, true),
                                    test::box_json("middle", {30, 30, 30}, {0, 330, 0}, true),
                                    test::box_json("top", {30, 30, 30}, {-60, 330, 0}, true)});
  const Json goals = Json::array(
      {test::on_top_of_json("middle", "base", 2.5), test::on_top_of_json("top", "middle", 2.5)});
  const Json sj = test::scene_json(ik(kStart), objects, goals);
  ProgramBuilder b(robot, sj);
  pick_and_place(b, "middle", {0, 0.33, kGraspHeight},
                 {0.002, 0.25, 0.030 + kGraspHeight + 0.0005});
  pick_and_place(b, "top", {-0.06, 0.33, kGraspHeight},
                 {0.002, 0.252, 0.060 + kGraspHeight + 0.0005});
  const Run r = run(sj, b);
  EXPECT_TRUE(r.physical.ok()) << r.json;
}

TEST_F(PhysicsScenes, ATallThinPartReleasedTiltedTipsAndUprightStands) {
  const Json objects = Json::array({test::box_json("post", {12, 12, 70}, {0, 250, 0}, true)});
  const Json sj = test::scene_json(ik(kStart), objects);
  const auto place = [&](double pitch) {
    ProgramBuilder b(robot, sj);
    // Gripped 20 mm below its top, set down at (0, 320) with the hand at `pitch`.
    pick_and_place(b, "post", {0, 0.25, 0.050}, {0, 0.32, 0.0505}, pitch);
    return run(sj, b);
  };
  const Run tilted = place(-ProgramBuilder::kHalfTurn + 0.25);
  EXPECT_TRUE(has(tilted.physical, ProblemKind::Tipped)) << tilted.json;
  const Run upright = place(-ProgramBuilder::kHalfTurn);
  EXPECT_TRUE(upright.physical.ok()) << upright.json;
}

TEST_F(PhysicsScenes, APartHeavierThanTheGripCanHoldSlipsAndALighterOneHolds) {
  // GP's holding force, 4.7 N a jaw: two jaws with friction 0.5 hold 4.7 N, 480 g.
  const auto carry = [&](double mass_g) {
    Json cube = test::box_json("cube", {30, 30, 30}, {0, 250, 0}, true);
    cube["mass"] = mass_g;
    const Json sj = test::scene_json(ik(kStart), Json::array({cube}));
    ProgramBuilder b(robot, sj);
    pick_and_place(b, "cube", {0, 0.25, kGraspHeight}, {0.1, 0.30, kGraspHeight + 0.0005});
    return run(sj, b);
  };
  const Run heavy = carry(600);
  EXPECT_TRUE(has(heavy.physical, ProblemKind::Slipped)) << heavy.json;
  const Run light = carry(350);
  EXPECT_TRUE(light.physical.ok()) << light.json;
}

TEST_F(PhysicsScenes, APartGrippedByItsVeryEdgeAtHighSpeedSlipsAndNotAtItsMiddleOrSlowly) {
  // A 310 g cube (30 mm, denser than steel: the weight is what counts), well
  // within GP's hold of 480 g at its middle. (Measured: gripped so, it slips
  // at SP 9 from 300 g and at SP 1 from 330 g.)
  // Gripped 23 mm off its centre along the fingers' width, the 20 mm wide
  // jaws cover 2 mm of it: its weight and the arm's acceleration turn it
  // about that narrow patch, against friction.
  const auto carry = [&](double off_centre_mm, int speed) {
    Json cube = test::box_json("cube", {30, 30, 30}, {0, 250, 0}, true);
    cube["mass"] = 310;
    const Json sj = test::scene_json(ik(kStart), Json::array({cube}));
    ProgramBuilder b(robot, sj);
    const double dy = off_centre_mm * 1e-3;
    pick_and_place(b, "cube", {0, 0.25 + dy, kGraspHeight},
                   {0.1, 0.30 + dy, kGraspHeight + 0.0005});
    physics::PhysicsOptions o;
    o.unit_speed = speed;
    return run(sj, b, o);
  };
  const Run edge_fast = carry(23, 9);
  EXPECT_TRUE(has(edge_fast.physical, ProblemKind::Slipped)) << edge_fast.json;
  const Run edge_slow = carry(23, 1);
  EXPECT_FALSE(has(edge_slow.physical, ProblemKind::Slipped)) << edge_slow.json;
  const Run middle_fast = carry(0, 9);
  EXPECT_TRUE(middle_fast.physical.ok()) << middle_fast.json;
}

// A peg let go 3 mm above the bottom of a hole; `blocker_mm` high a fixed
// disc lies on the hole's bottom (0: none).
Json insertion_scene(const Joints& q0, double blocker_mm) {
  Json objects = Json::array();
  objects.push_back(test::block_with_hole_json("block", {60, 60, 30}, 10, 20, {0, 250, 0}, false));
  objects.push_back(test::cylinder_json("peg", 8, 40, {0, 340, 0}, true));
  if (blocker_mm > 0)
    objects.push_back(test::cylinder_json("blocker", 5, blocker_mm, {0, 250, 10}, false));
  const Json goals =
      Json::array({{{"type", "inside"}, {"object", "peg"}, {"hole", "block"}, {"tolerance", 2.5}}});
  return test::scene_json(q0, objects, goals);
}

TEST_F(PhysicsScenes, AnInsertionBlockedShortJamsAndUnblockedReachesTheBottom) {
  const auto insert = [&](double blocker_mm) {
    const Json sj = insertion_scene(ik(kStart), blocker_mm);
    ProgramBuilder b(robot, sj);
    // Gripped 25 mm above the peg's bottom; let go with its bottom 3 mm above the hole's.
    pick_and_place(b, "peg", {0, 0.34, 0.025}, {0, 0.25, 0.010 + 0.003 + 0.025});
    return run(sj, b);
  };
  const Run blocked = insert(2);
  EXPECT_TRUE(has(blocked.physical, ProblemKind::Jammed)) << blocked.json;
  EXPECT_NEAR(blocked.physical.bottom_height("peg"), 0.012, 0.001);
  // Unblocked, the peg reaches the bottom (the run is not clean yet: the peg
  // rattles in the jaws and the hole, see the report of issue 15).
  const Run free = insert(0);
  EXPECT_FALSE(has(free.physical, ProblemKind::Jammed)) << free.json;
  EXPECT_NEAR(free.physical.bottom_height("peg"), 0.010, 0.001);
}

TEST_F(PhysicsScenes, ABallLetGoOnAFixedBallRollsOnAndOnTheTableRests) {
  const Json ball = {{"name", "ball"},
                     {"shape", "sphere"},
                     {"radius", 15},
                     {"position", {0, 340, 0}},
                     {"movable", true}};
  const Json dome = {{"name", "dome"},
                     {"shape", "sphere"},
                     {"radius", 20},
                     {"position", {0, 250, 0}},
                     {"movable", false}};
  const Json sj = test::scene_json(ik(kStart), Json::array({ball, dome}));
  const auto release_at = [&](const Vector3d& p) {
    ProgramBuilder b(robot, sj);
    pick_and_place(b, "ball", {0, 0.34, 0.012}, p);
    return run(sj, b);
  };
  // On the dome's top, 1 mm off its axis: it rolls off and on across the table.
  const Run rolling = release_at({0, 0.251, 0.040 + 0.012 + 0.0005});
  EXPECT_TRUE(has(rolling.physical, ProblemKind::Unstable)) << rolling.json;
  const Run resting = release_at({0, 0.32, 0.0125});
  EXPECT_FALSE(has(resting.physical, ProblemKind::Unstable)) << resting.json;
}

// The bundled scene's taught program and the experiments' refined programs
// (made with vdt teach / vdt experiment N --trials 2, trial 1's
// refined.json) pass the replay and the physical simulation at the default
// step: no physical problem, every goal met on the physical end state.
// Experiment 2's pole is held against the plates while it is lowered, which
// needs the contact resolved in more than two steps; experiment 3's cylinder
// enters the hole by a straight motion along its axis (docs/physics.md,
// "Checked cases").
TEST(PhysicsPrograms, TheBundledProgramAndExperiments1To3PassWithAndWithoutPhysics) {
  for (const char* name : {"pick_and_place", "experiment1", "experiment2", "experiment3"}) {
    const Task task =
        load_task(std::string(VDT_TEST_DATA_DIR) + "/physics/" + name + ".program.json");
    const Scene& scene = task_scene(task, name);
    const VerifyReport replay = verify_program(task.program, scene, task.robot);
    EXPECT_TRUE(replay.ok()) << name;
    const physics::PhysicsResult physical = physics::simulate(task);
    EXPECT_TRUE(physical.ok()) << name << physics::report_to_json(replay, physical, scene).dump(2);
  }
}

// The unit's time of `program` in `scene` as physics runs it: the move from
// the scene's start to the first waypoint (none when the program starts
// there, as taught ones do), then unit_program_duration.
double unit_time_from_start(const Program& program, const Scene& scene, const RobotModel& robot,
                            const physics::PhysicsOptions& options) {
  Waypoint start;
  start.q = scene.initial_joints;
  start.pose = tool_pose5(robot, start.q);
  return unit_segment_time(start, program.waypoints.front(), options.unit_speed) +
         unit_program_duration(program, options.unit_speed, options.grip_dwell);
}

// Physics runs on the unit's clock (issue 24, item 5): the program's part of
// the run lasts its unit_duration_s and the whole run that plus the 2 s of
// settling, within one step (each item's end is rounded to a step), for
// the bundled programs, the three experiments' and an unrefined taught
// program (the bundled trace: 874 waypoints, each a move from rest to rest).
TEST(PhysicsPrograms, ProgramsRunOnTheUnitsClockPlusTheSettling) {
  const physics::PhysicsOptions options;
  const RobotModel robot = load_robot_model("rv-m1");
  const Scene scene = load_scene(test::default_scene_path());
  TeachSession session(robot, scene);
  for (const hand::HandSample& sample : hand::read_trace_file(test::default_trace_path()))
    session.step(sample);
  const Program unrefined = session.program();
  ASSERT_GT(unrefined.waypoints.size(), 100u);
  std::vector<std::pair<std::string, Task>> tasks;
  for (const char* name : {"pick_and_place", "experiment1", "experiment2", "experiment3"})
    tasks.emplace_back(name, load_task(std::string(VDT_TEST_DATA_DIR) + "/physics/" + name +
                                       ".program.json"));
  const auto check = [&](const std::string& name, const Program& program, const Scene& in) {
    const double unit = unit_time_from_start(program, in, robot, options);
    const physics::PhysicsResult r = physics::simulate(program, in, robot, options);
    EXPECT_NEAR(r.program_end, unit, options.timestep) << name;
    EXPECT_NEAR(r.simulated, unit + options.settle_time, options.timestep) << name;
  };
  check("unrefined trace", unrefined, scene);
  for (const auto& [name, task] : tasks)
    check(name, task.program, task_scene(task, name));
}

TEST(PhysicsPrograms, Experiment3sProgramEntersTheHoleByAStraightMotion) {
  const Task task = load_task(std::string(VDT_TEST_DATA_DIR) + "/physics/experiment3.program.json");
  ASSERT_EQ(task.program.events.size(), 2u);
  const int release = task.program.events[1].waypoint;
  int straight = 0;
  for (int i = 0; i < release; ++i)
    straight += task.program.waypoints[i].motion == Motion::Straight;
  EXPECT_GE(straight, 1);
}

// Experiment 2's program at a 1 ms step (the arm's 4 ms contacts resolved in
// four steps, the parts' 6 ms in six) meets its goal too: the result has
// converged; at the old 4 ms everywhere the 2 ms step missed by 0.64 mm
// (docs/physics.md, "Checked cases").
TEST(PhysicsPrograms, Experiment2sPoleMeetsItsTouchingGoalWhenItsContactIsResolvedInFourSteps) {
  const Task task = load_task(std::string(VDT_TEST_DATA_DIR) + "/physics/experiment2.program.json");
  const Scene& scene = task_scene(task, "experiment2");
  physics::PhysicsOptions options;
  options.timestep = 0.001;  // [s]: half the default 2 ms
  const physics::PhysicsResult physical = physics::simulate(task, options);
  EXPECT_TRUE(physical.ok()) << physics::report_to_json(
                                    verify_program(task.program, scene, task.robot), physical,
                                    scene)
                                    .dump(2);
}

}  // namespace
}  // namespace vdt

namespace vdt {
namespace {

TEST(PhysicsCli, VerifyWithPhysicsAddsItsReportAndWritesTheModel) {
  test::TempDir dir("physics_cli");
  const std::string program = std::string(VDT_TEST_DATA_DIR) + "/physics/experiment1.program.json";
  const std::string mjcf = (dir.path() / "cell.xml").string();
  const test::CliRun plain = test::run_vdt("verify " + program, dir.path());
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_FALSE(nlohmann::json::parse(plain.out).contains("physics"));
  const test::CliRun run =
      test::run_vdt("verify " + program + " --physics --write-mjcf " + mjcf, dir.path());
  ASSERT_EQ(run.code, 0) << run.err << run.out;
  const nlohmann::json report = nlohmann::json::parse(run.out);
  EXPECT_EQ(report["physics"]["engine"], "mujoco");
  EXPECT_EQ(report["physics"]["version"], "2.2.2");
  EXPECT_GT(report["physics"]["simulated_s"].get<double>(), 2.0);
  EXPECT_EQ(report["goals"].size(), 2u);
  EXPECT_EQ(read_text_file(mjcf).rfind("<mujoco model=", 0), 0u);
  // --write-mjcf alone is refused: it needs --physics.
  EXPECT_EQ(test::run_vdt("verify " + program + " --write-mjcf " + mjcf, dir.path()).code, 2);
}

// The jaws press with the arm's own force: the RV-M1's 11.77 N at GP 15 as
// its description gives it, a URDF arm's from its side file; a close's level
// scales it (the power-on GP 10 in the model as written).
TEST(PhysicsModel, TheJawsPressWithTheArmsDescribedForceScaledByTheLevel) {
  const RobotModel rv = load_robot_model("rv-m1");
  EXPECT_DOUBLE_EQ(physics::grip_force_at(rv, 15), 1.2 * 9.80665 / (2 * 0.5));
  EXPECT_DOUBLE_EQ(physics::grip_force_at(rv, 6), 6 * 1.2 * 9.80665 / (2 * 0.5) / 15);
  EXPECT_DOUBLE_EQ(physics::grip_force_at(rv, 99), physics::grip_force_at(rv, 15));
  const test::TempDir dir;
  std::filesystem::copy(test::test_arm_path("ur5_description"), dir.path() / "ur5_description",
                        std::filesystem::copy_options::recursive);
  std::ofstream(dir.path() / "ur5_description/urdf/ur5.vdt.json")
      << R"({"format": "vdt-arm", "version": 1, "units": {"length": "mm", "angle": "deg"},)"
      << R"( "tool_link": "tool0", "gripper": {"force": 30}})";
  const RobotModel ur5 =
      load_arm_model((dir.path() / "ur5_description/urdf/ur5.urdf").string(), UrdfOptions{});
  EXPECT_DOUBLE_EQ(physics::grip_force_at(ur5, 15), 30);
  const std::string xml = physics::build_mjcf(test::build_scene(test::scene_json(Joints{}, Json::array())), ur5);
  EXPECT_NE(xml.find("forcerange=\"-20 20\""), std::string::npos) << "GP 10 of 30 N at 15";
}

TEST(PhysicsModel, NamesFromTheSceneAreEscapedForXml) {
  const RobotModel robot = load_robot_model("rv-m1");
  const Json sj = test::scene_json(
      Joints{}, Json::array({test::box_json("a&b<\"c\">'", {30, 30, 30}, {0, 300, 0}, true)}));
  const std::string xml = physics::build_mjcf(test::build_scene(sj), robot);
  EXPECT_NE(xml.find("object:a&amp;b&lt;&quot;c&quot;&gt;&apos;"), std::string::npos);
  EXPECT_EQ(xml.find("a&b"), std::string::npos);
}

}  // namespace
}  // namespace vdt

// Issue 24, item 2: physics on every scene. Every bundled scene and a scene
// with every shape kind (meshes from ASCII and binary STL and OBJ files) go
// through `vdt verify --physics`, the program kept in another folder than
// the scene and its mesh files.
namespace vdt {
namespace {

// The physical problem kinds: none may appear where nothing is moved.
bool is_physical_problem(const Json& problem) {
  const std::string kind = problem.at("kind").get<std::string>();
  return kind == "slipped" || kind == "tipped" || kind == "unstable" || kind == "jammed" ||
         kind == "displaced";
}

TEST(PhysicsEveryScene, EveryBundledSceneGoesThroughVerifyWithPhysics) {
  test::TempDir dir("bundled");
  const std::vector<std::string> scenes = test::bundled_scene_paths();
  ASSERT_GE(scenes.size(), 6u);
  for (const std::string& path : scenes) {
    // The arm holds still at the scene's start for a second; the parts settle.
    const Scene scene = load_scene(path);
    const RobotModel robot = load_scene_robot(scene);
    Program program = test::empty_program_for(robot, scene.json, "tests: still");
    for (double t : {0.0, 1.0}) {
      Waypoint w;
      w.t = t;
      w.q = scene.initial_joints;
      w.pose = tool_pose5(robot, w.q);
      w.opening = robot.max_opening;
      program.waypoints.push_back(w);
    }
    const std::string file = dir.file(std::filesystem::path(path).stem().string() + ".json");
    save_program(file, program);
    const test::CliRun run = test::run_vdt("verify " + file + " --physics", dir.path());
    ASSERT_TRUE(run.code == 0 || run.code == 1) << path << ": " << run.err;
    const Json report = Json::parse(run.out);
    EXPECT_EQ(report.at("physics").at("engine"), "mujoco") << path;
    for (const Json& p : report.at("problems"))
      EXPECT_FALSE(is_physical_problem(p)) << path << ": " << p.dump();
  }
}

TEST_F(Physics, ASceneOfEveryShapeKindGoesThroughVerifyWithPhysicsWhereverTheProgramIs) {
  test::TempDir dir("kinds");
  std::filesystem::create_directories(dir.path() / "cell" / "parts");
  std::filesystem::create_directories(dir.path() / "programs");
  const std::vector<test::Triangle_mm> cube = test::cube_triangles(30);
  test::write_stl(dir.file("cell/parts/ascii.stl"), cube);
  test::write_binary_stl(dir.file("cell/parts/binary.stl"), cube);
  test::write_obj(dir.file("cell/parts/cube.obj"), test::cube_triangles(24));
  const Json compound = {{"name", "tray"},
                         {"shape", "compound"},
                         {"position", {-120, 330, 0}},
                         {"movable", true},
                         {"parts",
                          {{{"shape", "box"}, {"size", {40, 40, 4}}, {"position", {0, 0, 0}}},
                           {{"shape", "box"}, {"size", {40, 4, 16}}, {"position", {0, 18, 4}}}}}};
  const Json ball = {{"name", "ball"},
                     {"shape", "sphere"},
                     {"radius", 12},
                     {"position", {120, 330, 0}},
                     {"movable", true}};
  const Json objects = Json::array(
      {test::mesh_json("cube", "parts/binary.stl", {0, 250, 0}, true),
       test::mesh_json("ascii", "parts/ascii.stl", {-120, 180, 0}, true),
       test::mesh_json("obj", "parts/cube.obj", {120, 180, 0}, false),
       test::box_json("box", {30, 30, 30}, {-120, 250, 0}, true),
       test::cylinder_json("cylinder", 10, 30, {120, 250, 0}, true), compound, ball,
       test::block_with_hole_json("block", {60, 60, 30}, 10, 20, {0, 400, 0}, false)});
  const std::string scene_file = dir.file("cell/kinds.json");
  std::ofstream(scene_file) << test::scene_json(ik(kStart), objects).dump(2);
  const Scene scene = load_scene(scene_file);
  ProgramBuilder b(robot, scene.json);
  pick_and_place(b, "cube", {0, 0.25, kGraspHeight}, {0, 0.32, kGraspHeight + 0.0005});
  const std::string program = dir.file("programs/kinds.program.json");
  save_program(program, b.program());
  const test::CliRun run = test::run_vdt("verify " + program + " --physics", dir.path());
  ASSERT_EQ(run.code, 0) << run.err << run.out;
  const Json report = Json::parse(run.out);
  EXPECT_EQ(report.at("physics").at("engine"), "mujoco");
  EXPECT_TRUE(report.at("problems").empty()) << run.out;
  // The mesh cube was carried to its place.
  const Json& at = report.at("objects").at("cube").at("position");
  EXPECT_NEAR(at[0].get<double>(), 0, 1.0) << run.out;
  EXPECT_NEAR(at[1].get<double>(), 320, 1.0) << run.out;
}

}  // namespace
}  // namespace vdt

// Issue 24, item 3: the gripper's force as programmed. A 700 g, 30 mm cube of
// friction 0.5 weighs 6.9 N: GP 15, 15, 3 holds it with 11.8 N a jaw
// (0.78 N a level), the default GP 10, 6, 3 retains only 4.7 N and drops
// it, and GP 15, 6, 3 drops it too once the starting force's 0.3 s are over.
namespace vdt {
namespace {

class PhysicsGrip : public Physics {
 protected:
  Run carry(const GripForce& grip) const {
    Json cube = test::box_json("cube", {30, 30, 30}, {0, 250, 0}, true);
    cube["mass"] = 700;
    cube["friction"] = 0.5;
    const Json sj = test::scene_json(ik(kStart), Json::array({cube}));
    ProgramBuilder b(robot, sj);
    pick_and_place(b, "cube", {0, 0.25, kGraspHeight}, {0.1, 0.30, kGraspHeight + 0.0005});
    Program program = b.program();
    program.events.front().grip = grip;
    const Scene scene = test::build_scene(sj);
    Run r;
    r.physical = physics::simulate(program, scene, robot);
    r.replay = verify_program(program, scene, robot);
    r.json = physics::report_to_json(r.replay, r.physical, scene).dump(2);
    return r;
  }
};

TEST_F(PhysicsGrip, Gp15And15Carries700GramsThatTheDefaultAnd15And6Drop) {
  const Run held = carry({15, 15, 0.3});
  EXPECT_TRUE(held.physical.ok()) << held.json;
  EXPECT_NEAR(held.physical.end_pose("cube").translation().x(), 0.1, 0.002) << held.json;
  const Run by_default = carry({});
  EXPECT_TRUE(has(by_default.physical, ProblemKind::Slipped)) << by_default.json;
  const Run retained_6 = carry({15, 6, 0.3});
  EXPECT_TRUE(has(retained_6.physical, ProblemKind::Slipped)) << retained_6.json;
}

}  // namespace
}  // namespace vdt

// Issue 24, item 4: each part keeps its own support. A ball let go on a fixed
// ramp tilted 10 degrees rolls down it and away over the table: it is
// displaced, with the distance it came to rest from where it was let go; let
// go on the same support level, it stays.
namespace vdt {
namespace {

TEST_F(PhysicsScenes, ABallLetGoOnATiltedRampIsDisplacedAndOnALevelOneStays) {
  const auto release_on = [&](double tilt_deg) {
    // A fixed 100 x 200 x 20 mm board at y = 300 mm, turned about x so that it
    // falls towards +y (away from the arm), its low corner just above the table.
    const Json board = {{"name", "ramp"},           {"shape", "box"},
                        {"size", {100, 200, 20}},   {"position", {0, 300, 18}},
                        {"rpy", {-tilt_deg, 0, 0}}, {"movable", false}};
    const Json ball = {{"name", "ball"},
                       {"shape", "sphere"},
                       {"radius", 15},
                       {"position", {100, 250, 0}},
                       {"movable", true}};
    const Json sj = test::scene_json(ik(kStart), Json::array({board, ball}));
    // The board's top above its centre [m], and the ball let go 1 mm above it.
    const double top = 0.018 + 0.020 * std::cos(deg_to_rad(tilt_deg));
    ProgramBuilder b(robot, sj);
    pick_and_place(b, "ball", {0.1, 0.25, 0.012}, {0, 0.30, top + 0.012 + 0.001});
    return run(sj, b);
  };
  const auto displaced = [](const Run& r) -> const Problem* {
    for (const Problem& p : r.physical.problems)
      if (p.kind == ProblemKind::Displaced)
        return &p;
    return nullptr;
  };
  const Run tilted = release_on(10);
  const Problem* rolled = displaced(tilted);
  ASSERT_NE(rolled, nullptr) << tilted.json;
  EXPECT_GT(rolled->value, 0.05) << tilted.json;
  EXPECT_EQ(rolled->parts, std::vector<std::string>{"ball"});
  EXPECT_NE(tilted.json.find("\"distance_mm\""), std::string::npos);
  const Run level = release_on(0);
  EXPECT_EQ(displaced(level), nullptr) << level.json;
}

}  // namespace
}  // namespace vdt

namespace vdt {
namespace {

// A step far too long for the contacts blows MuJoCo's accelerations up; MuJoCo
// then resets its data and carries on from time 0. The run must say so
// instead of reporting that reset run, and MuJoCo must leave no
// MUJOCO_LOG.TXT in the working directory.
TEST(PhysicsPrograms, ADivergingSimulationIsAnErrorAndLeavesNoLogFile) {
  const Task task = load_task(std::string(VDT_TEST_DATA_DIR) + "/physics/experiment2.program.json");
  physics::PhysicsOptions options;
  options.timestep = 0.2;
  const test::TempDir dir("diverge");
  const test::ScopedWorkingDirectory cwd(dir.path());
  try {
    physics::simulate(task, options);
    FAIL() << "a 0.2 s step ran to the end";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("diverged"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "MUJOCO_LOG.TXT"));
}

}  // namespace
}  // namespace vdt
