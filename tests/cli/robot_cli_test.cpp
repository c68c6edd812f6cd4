// vdt robot --urdf OUT: the file urdfdom's parser reads, with the robot's
// links, joints and ranges (the full comparison is tests/robot/urdf_test.cpp).

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/robot/robot_model.hpp"

namespace vdt {
namespace {

TEST(RobotCli, WritesTheUrdfOfTheRvM1) {
  test::TempDir dir;
  const std::string out = dir.file("rv-m1.urdf");
  const test::CliRun run = test::run_vdt("robot --urdf " + out, dir.path());
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(parse_json(run.out, {"stdout"})["urdf"], out);
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(read_text_file(out));
  ASSERT_TRUE(model);
  const RobotModel robot = load_robot_model("rv-m1");
  EXPECT_EQ(model->links_.size(), robot.components.size());
  EXPECT_EQ(model->joints_.size(), robot.components.size() - 1);
  for (int k = 0; k < kNumJoints; ++k) {
    const auto joint = model->getJoint(robot.joint_names[k]);
    ASSERT_TRUE(joint && joint->limits) << robot.joint_names[k];
    EXPECT_DOUBLE_EQ(joint->limits->lower, robot.lower[k]);
    EXPECT_DOUBLE_EQ(joint->limits->upper, robot.upper[k]);
  }
  // --urdf is required; a bad robot name is bad input.
  EXPECT_EQ(test::run_vdt("robot", dir.path()).code, 2);
  EXPECT_EQ(test::run_vdt("robot --urdf " + out + " --robot nosuch", dir.path()).code, 2);
}

}  // namespace
}  // namespace vdt
