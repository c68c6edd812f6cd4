#include "vdt/physics/physics.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "support/program_builder.hpp"
#include "support/scene_builder.hpp"
#include "vdt/physics/report.hpp"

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

  Joints ik(const Vector3d& p) const {
    return solve_ik(robot, Pose5{p, -ProgramBuilder::kHalfTurn, 0}, Joints{}).q;
  }

  // Picks the part at p_from (tool position at the grasp) and lets it go with
  // the tool at p_to, then lifts the hand.
  static void pick_and_place(ProgramBuilder& b, const std::string& part, const Vector3d& p_from,
                             const Vector3d& p_to, double pitch = -ProgramBuilder::kHalfTurn) {
    const double down = -ProgramBuilder::kHalfTurn;
    b.to({p_from.x(), p_from.y(), kCarryHeight}).to(p_from).close(part);
    b.to({p_from.x(), p_from.y(), kCarryHeight});
    b.to({p_to.x(), p_to.y(), kCarryHeight}, pitch).to(p_to, pitch).open(part);
    b.to({p_to.x(), p_to.y(), kCarryHeight}, down);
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
