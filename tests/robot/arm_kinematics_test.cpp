// Kinematics of public arms read from their URDFs: the compact chain agrees
// with the FK of every link, the numeric IK returns to a random reachable
// target within the CLI's tolerances (seeded, at least 99 % of targets) and
// stays within the limits, an unreachable target fails with its reason, and
// a warm solve allocates nothing.

#include "vdt/robot/arm_kinematics.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "support/allocation_counter.hpp"
#include "vdt/core/pose.hpp"
#include "vdt/robot/arm_model.hpp"
#include "vdt/robot/kinematics.hpp"
#include "vdt/robot/urdf_reader.hpp"

namespace vdt {
namespace {

struct TestArm {
  const char* file;
  const char* tool_link;
};

const TestArm kArms[] = {
    {"ur5_description/urdf/ur5.urdf", "tool0"},
    {"panda/urdf/panda.urdf", "panda_hand_tcp"},
    {"kinova/kinova.urdf", "j2s6s200_end_effector"},
};

ArmDescription load(const TestArm& a) {
  return load_urdf_arm(std::string(VDT_TEST_DATA_DIR) + "/robots/" + a.file, {a.tool_link, {}});
}

/// Random joints within the limits (continuous joints in [-pi, pi]).
ArmJoints random_joints(const ArmDescription& arm, std::mt19937& random) {
  ArmJoints q(arm.dof());
  for (int i = 0; i < arm.dof(); ++i) {
    const ArmJoint& j = arm.joints[arm.chain[i]];
    const double lo = std::isfinite(j.lower) ? j.lower : -M_PI;
    const double hi = std::isfinite(j.upper) ? j.upper : M_PI;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(random);
  }
  return q;
}

class ArmKinematics : public ::testing::TestWithParam<TestArm> {};

TEST_P(ArmKinematics, TheSolversChainAgreesWithTheFkOfEveryLink) {
  const ArmDescription arm = load(GetParam());
  ArmIkSolver solver(arm);
  ArmFrames frames;
  frames.resize(arm);
  std::mt19937 random(7);
  for (int n = 0; n < 200; ++n) {
    const ArmJoints q = random_joints(arm, random);
    arm_forward_kinematics(arm, q, 0, frames);
    const Isometry3d X_compact = solver.tool_pose(q);
    EXPECT_LT((frames.X_WL[arm.tool_link].matrix() - X_compact.matrix()).norm(), 1e-12);
  }
}

TEST_P(ArmKinematics, IkReachesAtLeast99PercentOfRandomReachableTargets) {
  const ArmDescription arm = load(GetParam());
  ArmIkSolver solver(arm);
  std::mt19937 random(11);
  // Each target the FK of random joints, each start other random joints.
  constexpr int kTargets = 1000;
  int solved = 0;
  for (int n = 0; n < kTargets; ++n) {
    const Isometry3d X_target = solver.tool_pose(random_joints(arm, random));
    const ArmJoints current = random_joints(arm, random);
    const ArmIkResult r = solver.solve(X_target, current);
    if (!r.ok()) continue;
    ++solved;
    EXPECT_TRUE(arm_within_limits(arm, r.q));
    const Isometry3d X = solver.tool_pose(r.q);
    EXPECT_LT((X.translation() - X_target.translation()).norm(), 1e-6);  // 0.001 mm
    EXPECT_LT(rotation_angle_between(X.linear(), X_target.linear()), 1.7e-5);  // 0.001 deg
  }
  EXPECT_GE(solved, kTargets * 99 / 100) << GetParam().file;
  std::printf("%s: solved %d of %d random reachable targets (%.1f %%)\n", GetParam().file, solved,
              kTargets, 100.0 * solved / kTargets);
}

TEST_P(ArmKinematics, AWarmSolveAllocatesNothing) {
  if (!test::counting_available()) GTEST_SKIP() << "no allocation counter (sanitizer build)";
  const ArmDescription arm = load(GetParam());
  ArmIkSolver solver(arm);
  std::mt19937 random(5);
  const ArmJoints start = random_joints(arm, random);
  solver.solve(solver.tool_pose(random_joints(arm, random)), start);  // warm
  // Far starts, so that most solves try several seeds; and an unreachable target.
  for (int n = 0; n < 20; ++n) {
    const Isometry3d X_target = solver.tool_pose(random_joints(arm, random));
    const ArmJoints current = random_joints(arm, random);
    const test::AllocationCount count;
    const ArmIkResult r = solver.solve(X_target, current);
    EXPECT_EQ(count.count(), 0) << "solve " << n << " after " << r.seeds_tried << " seeds";
  }
  const test::AllocationCount count;
  const ArmIkResult far = solver.solve(make_pose(Vector3d(5, 0, 0.3)), start);
  EXPECT_FALSE(far.ok());
  EXPECT_EQ(count.count(), 0) << "an unreachable target";
}

TEST_P(ArmKinematics, AWarmSolveOfTheArmsModelAllocatesNothing) {
  if (!test::counting_available()) GTEST_SKIP() << "no allocation counter (sanitizer build)";
  const RobotModel robot =
      load_arm_model(std::string(VDT_TEST_DATA_DIR) + "/robots/" + GetParam().file,
                     UrdfOptions{GetParam().tool_link, {}});
  ASSERT_TRUE(robot.arm);
  std::mt19937 random(9);
  Joints q_true(robot.dof());
  const ArmJoints q = random_joints(*robot.arm, random);
  for (int i = 0; i < robot.dof(); ++i) q_true[i] = q[i];
  const Isometry3d X_WT = tool_pose(robot, q_true);
  Joints current = q_true;
  for (int i = 0; i < robot.dof(); ++i) current[i] += 0.05;
  solve_ik(robot, X_WT, current);  // builds this thread's solver for the description
  const test::AllocationCount count;
  const IkResult r = solve_ik(robot, X_WT, current);
  EXPECT_EQ(count.count(), 0);
  EXPECT_TRUE(r.ok());
}

TEST_P(ArmKinematics, FromANearbyStartTheAnswerIsTheNearbySolution) {
  const ArmDescription arm = load(GetParam());
  ArmIkSolver solver(arm);
  std::mt19937 random(3);
  for (int n = 0; n < 50; ++n) {
    ArmJoints q_true = random_joints(arm, random);
    const Isometry3d X_target = solver.tool_pose(q_true);
    ArmJoints current = q_true;
    for (int i = 0; i < arm.dof(); ++i) current[i] += 0.02;
    const ArmIkResult r = solver.solve(X_target, current);
    ASSERT_TRUE(r.ok()) << r.message();
    // A 6-axis arm comes back to the start's solution; a redundant one to one
    // no farther from the start, within 1 % (the steps are least-norm).
    if (arm.dof() <= 6)
      EXPECT_LT((r.q - q_true).cwiseAbs().maxCoeff(), 1e-4);
    else
      EXPECT_LE((r.q - current).norm(), 1.01 * (q_true - current).norm());
    EXPECT_EQ(r.seeds_tried, 1);
  }
}

TEST_P(ArmKinematics, AnUnreachableTargetFailsWithItsDistance) {
  const ArmDescription arm = load(GetParam());
  const Isometry3d far = make_pose(Vector3d(5, 0, 0.3));
  const ArmIkResult r = arm_solve_ik(arm, far, ArmJoints::Zero(arm.dof()));
  EXPECT_FALSE(r.ok());
  EXPECT_GT(r.position_error, 3.0);
  EXPECT_NE(r.message().find("no solution within the joint limits"), std::string::npos) << r.message();
  EXPECT_TRUE(arm_within_limits(arm, r.q));
}

INSTANTIATE_TEST_SUITE_P(PublicArms, ArmKinematics, ::testing::ValuesIn(kArms),
                         [](const auto& info) {
                           std::string n = info.param.tool_link;
                           for (char& c : n) if (!isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

/// Where the counter's own test keeps its allocations, so that none is elided.
void* volatile g_keep = nullptr;

TEST(AllocationCounter, CountsOperatorNewAndEigensMalloc) {
  if (!test::counting_available()) GTEST_SKIP() << "no allocation counter (sanitizer build)";
  const test::AllocationCount count;
  int* p = new int(3);
  g_keep = p;
  Eigen::VectorXd v(40);
  g_keep = v.data();
  delete p;
  EXPECT_EQ(count.count(), 2);
}

TEST(ArmKinematics, FingersOpenByHalfTheOpeningEachAndMimicJointsFollow) {
  const ArmDescription arm = load(kArms[1]);
  ArmFrames frames;
  frames.resize(arm);
  arm_forward_kinematics(arm, ArmJoints::Zero(7), 0.06, frames);
  const int f1 = arm.find_joint("panda_finger_joint1");
  const int f2 = arm.find_joint("panda_finger_joint2");
  EXPECT_DOUBLE_EQ(frames.joint_values[f1], 0.03);
  EXPECT_DOUBLE_EQ(frames.joint_values[f2], 0.03);
  const Vector3d left = frames.X_WL[arm.find_link("panda_leftfinger")].translation();
  const Vector3d right = frames.X_WL[arm.find_link("panda_rightfinger")].translation();
  EXPECT_NEAR((left - right).norm(), 0.06, 1e-9);
  // Beyond the panda's 40 mm stroke per finger the joint stops at its limit.
  arm_forward_kinematics(arm, ArmJoints::Zero(7), 1.0, frames);
  EXPECT_DOUBLE_EQ(frames.joint_values[f1], arm.joints[f1].upper);
}

}  // namespace
}  // namespace vdt
