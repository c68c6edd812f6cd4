#include "vdt/physics/physics.hpp"

#include <gtest/gtest.h>

#include "support/program_builder.hpp"
#include "support/scene_builder.hpp"
#include "vdt/physics/report.hpp"

namespace vdt {
namespace {

using test::ProgramBuilder;

class Physics : public ::testing::Test {
 protected:
  void SetUp() override { robot = load_robot_model("rv-m1"); }

  Joints ik(const Vector3d& p) const {
    return solve_ik(robot, Pose5{p, -ProgramBuilder::kHalfTurn, 0}, Joints{}).q;
  }

  RobotModel robot;
};

TEST_F(Physics, APickAndPlaceOfACubePasses) {
  const Vector3d start(0.0, 0.25, 0.12);
  const Json objects = Json::array({test::box_json("cube", {30, 30, 30}, {0, 250, 0}, true)});
  const Json goals = Json::array({{{"type", "at"},
                                   {"object", "cube"},
                                   {"position", {0, 320, 0}},
                                   {"rpy", {0, 0, 0}},
                                   {"tolerance", 2},
                                   {"tolerance_deg", 2}}});
  const Json sj = test::scene_json(ik(start), objects, goals);
  const Scene scene = test::build_scene(sj);
  ProgramBuilder b(robot, sj);
  b.to(start).to({0.0, 0.25, 0.012}).close("cube").to({0.0, 0.25, 0.10});
  b.to({0.0, 0.32, 0.10}).to({0.0, 0.32, 0.0125}).open("cube").to({0.0, 0.32, 0.12});
  const physics::PhysicsResult r = physics::simulate(b.program(), scene, robot);
  const VerifyReport replay = verify_program(b.program(), scene, robot);
  EXPECT_TRUE(r.ok()) << physics::report_to_json(replay, r, scene).dump(2);
  EXPECT_EQ(r.engine_version, 222);
  EXPECT_GT(r.simulated, r.program_end);
}

}  // namespace
}  // namespace vdt
