#include "vdt/robot/kinematics.hpp"

#include <gtest/gtest.h>

#include <random>

#include "vdt/core/units.hpp"

namespace vdt {
namespace {

class Kinematics : public ::testing::Test {
 protected:
  RobotModel model = load_robot_model("rv-m1");

  static Joints deg(double a, double b, double c, double d, double e) {
    return {deg_to_rad(a), deg_to_rad(b), deg_to_rad(c), deg_to_rad(d), deg_to_rad(e)};
  }
  Joints random_joints(std::mt19937_64& rng) const {
    Joints q;
    for (int j = 0; j < kNumJoints; ++j)
      q[j] = std::uniform_real_distribution<double>(model.lower[j], model.upper[j])(rng);
    return q;
  }
};

// Positions worked out by hand from the dimensions (300, 250, 160, 72 + 110).
TEST_F(Kinematics, ForwardMatchesHandWorkedPoses) {
  struct Case {
    Joints q;
    Vector3d p_mm;
  };
  const Case cases[] = {
      {deg(0, 0, 0, 0, 0), {0, 592, 300}},       {deg(90, 0, 0, 0, 0), {592, 0, 300}},
      {deg(-90, 0, 0, 0, 0), {-592, 0, 300}},    {deg(0, 90, -90, 0, 0), {0, 342, 550}},
      {deg(0, 0, 0, -90, 0), {0, 410, 118}},     {deg(0, 90, 0, 0, 0), {0, 0, 892}},
      {deg(0, 90, -90, -90, 33), {0, 160, 368}},
  };
  for (const Case& c : cases) {
    const Vector3d p = tool_pose(model, c.q).translation() * 1000.0;
    EXPECT_LT((p - c.p_mm).norm(), 1e-9) << p.transpose();
  }
}

// GuillermoEchague/Control-Cooperativo-Tesis, "Mitsubishi RV-M1/cine_dir5.m",
// a model used with a real unit, written out here in its own terms: with
// dg = 72 + m (m its tool length, 150), r = a2 cos th2 + a3 cos(th2 + th3) +
// dg cos(th2 + th3 + th4), x = sind(th1) r, y = cosd(th1) r, z = d1 + a2 sin th2
// + a3 sin(th2 + th3) + dg sin(th2 + th3 + th4). A positive J1 turns the arm
// from +Y towards +X (clockwise seen from above).
TEST(KinematicsJ1Sense, AgreesWithCineDir5) {
  const RobotModel model150 = load_robot_model("rv-m1", 0.150);
  const double a2 = 250, a3 = 160, dg = 72 + 150, d1 = 300;
  const double poses[][5] = {{90, 0, 0, 0, 0},
                             {30, 20, -40, -10, 0},
                             {-120, 60, -90, 10, 45},
                             {150, -10, -5, -80, 0},
                             {-45, 80, -110, 30, -170}};
  for (const auto& th : poses) {
    const auto d = [](double v) { return deg_to_rad(v); };
    const double r = a2 * std::cos(d(th[1])) + a3 * std::cos(d(th[1] + th[2])) +
                     dg * std::cos(d(th[1] + th[2] + th[3]));
    const Vector3d expected(std::sin(d(th[0])) * r, std::cos(d(th[0])) * r,
                            d1 + a2 * std::sin(d(th[1])) + a3 * std::sin(d(th[1] + th[2])) +
                                dg * std::sin(d(th[1] + th[2] + th[3])));
    const Joints q{d(th[0]), d(th[1]), d(th[2]), d(th[3]), d(th[4])};
    EXPECT_LT((tool_pose(model150, q).translation() * 1000.0 - expected).norm(), 1e-9)
        << "J1 " << th[0];
    // The component hierarchy turns the same way.
    RobotFrames frames;
    frames.resize(model150);
    forward_kinematics(model150, q, 0.0, frames);
    EXPECT_LT((frames.X_WT.translation() * 1000.0 - expected).norm(), 1e-9);
  }
}

TEST(KinematicsJ1Sense, AzimuthHelpersAreInverse) {
  EXPECT_NEAR(arm_azimuth(0), 0.5 * kPi, 1e-15);
  EXPECT_NEAR(arm_azimuth(deg_to_rad(90)), 0, 1e-15);
  for (double j1 : {-2.5, -1.0, 0.0, 0.3, 2.6})
    EXPECT_NEAR(j1_for_azimuth(arm_azimuth(j1)), j1, 1e-12);
}

TEST_F(Kinematics, ZeroPoseToolFrameAxes) {
  const Matrix3d R = tool_pose(model, Joints{}).linear();
  EXPECT_TRUE(R.col(0).isApprox(Vector3d::UnitY(), 1e-15));
  EXPECT_TRUE(R.col(1).isApprox(-Vector3d::UnitX(), 1e-15));
  EXPECT_TRUE(R.col(2).isApprox(Vector3d::UnitZ(), 1e-15));
  // Pitch -90 points the approach straight down.
  const Matrix3d R_down = tool_pose(model, deg(0, 0, 0, -90, 0)).linear();
  EXPECT_TRUE(R_down.col(0).isApprox(-Vector3d::UnitZ(), 1e-15));
}

TEST_F(Kinematics, HierarchyAgreesWithClosedFormOnRandomJoints) {
  std::mt19937_64 rng(7);
  RobotFrames frames;
  frames.resize(model);
  for (int i = 0; i < 2000; ++i) {
    const Joints q = random_joints(rng);
    forward_kinematics(model, q, 0.03, frames);
    const Isometry3d X = tool_pose(model, q);
    EXPECT_LT((frames.X_WT.translation() - X.translation()).norm(), 1e-12);
    EXPECT_LT((frames.X_WT.linear() - X.linear()).norm(), 1e-12);
  }
}

TEST_F(Kinematics, FingersOpenSymmetricallyAndClamp) {
  RobotFrames frames;
  frames.resize(model);
  forward_kinematics(model, Joints{}, 0.04, frames);
  const Vector3d left = frames.X_WL[model.finger_index[0]].translation();
  const Vector3d right = frames.X_WL[model.finger_index[1]].translation();
  EXPECT_NEAR((left - right).norm(), 0.04, 1e-12);
  EXPECT_NEAR(left.x(), -0.02, 1e-12);  // fingers close along y_T = -X_W
  forward_kinematics(model, Joints{}, 1.0, frames);
  EXPECT_NEAR((frames.X_WL[7].translation() - frames.X_WL[8].translation()).norm(),
              model.max_opening, 1e-12);
}

TEST_F(Kinematics, InverseAfterForwardOnSeededRandomJoints) {
  std::mt19937_64 rng(20261214);
  int solved = 0;
  for (int i = 0; i < 100000; ++i) {
    const Joints q = random_joints(rng);
    const Pose5 target = tool_pose5(model, q);
    const IkResult res = solve_ik(model, target, q);
    ASSERT_TRUE(res.ok()) << res.message(model);
    ++solved;
    // The solution reproduces the pose (position and full orientation).
    const Isometry3d X_goal = tool_pose(model, q), X = tool_pose(model, res.q);
    ASSERT_LT((X.translation() - X_goal.translation()).norm(), 1e-9);
    ASSERT_LT(rotation_angle_between(X.linear(), X_goal.linear()), 1e-9);
    // Seeded with the true joints, it returns them (the elbow-up branch is unique).
    for (int j = 0; j < kNumJoints; ++j)
      ASSERT_NEAR(wrap_angle(res.q[j] - q[j]), 0, 1e-7);
  }
  EXPECT_EQ(solved, 100000);
}

TEST_F(Kinematics, InverseFromFullPoseAfterForward) {
  std::mt19937_64 rng(99);
  for (int i = 0; i < 20000; ++i) {
    const Joints q = random_joints(rng);
    const Isometry3d X_goal = tool_pose(model, q);
    const IkResult res = solve_ik(model, X_goal, Joints{});
    ASSERT_TRUE(res.ok()) << res.message(model);
    const Isometry3d X = tool_pose(model, res.q);
    ASSERT_LT((X.translation() - X_goal.translation()).norm(), 1e-9);
    ASSERT_LT(rotation_angle_between(X.linear(), X_goal.linear()), 1e-9);
  }
}

TEST_F(Kinematics, OutOfReachSaysHowFar) {
  // Straight out, 30 mm beyond full reach: wrist centre 440 mm from shoulder.
  Pose5 t;
  t.p_WT = Vector3d(0, 0.622, 0.300);
  const IkResult res = solve_ik(model, t, Joints{});
  EXPECT_EQ(res.failure, IkFailure::OutOfReach);
  EXPECT_NEAR(res.excess(), 0.030, 1e-12);
  EXPECT_EQ(res.message(model), "out of reach: wrist centre 440.0 mm from shoulder, max 410.0 mm");
}

TEST_F(Kinematics, TooCloseIsAnElbowLimit) {
  // Wrist centre 150 mm from the shoulder needs J3 beyond -110 deg.
  Pose5 t;
  t.p_WT = Vector3d(0, 0.150 + 0.182, 0.300);
  const IkResult res = solve_ik(model, t, Joints{});
  EXPECT_EQ(res.failure, IkFailure::JointLimit);
  EXPECT_EQ(res.joint, 2);
  const double c3 = (0.15 * 0.15 - 0.25 * 0.25 - 0.16 * 0.16) / (2 * 0.25 * 0.16);
  EXPECT_NEAR(res.value, -std::acos(c3), 1e-12);
  EXPECT_EQ(res.message(model), "J3 -145.1 deg outside [-110.0, 0.0]");
  EXPECT_NEAR(res.excess(), std::acos(c3) - deg_to_rad(110), 1e-12);
  // Closer still than |L1 - L2| = 90 mm: out of reach, below the minimum.
  t.p_WT = Vector3d(0, 0.05 + 0.182, 0.300);
  const IkResult res2 = solve_ik(model, t, Joints{});
  EXPECT_EQ(res2.failure, IkFailure::OutOfReach);
  EXPECT_EQ(res2.message(model), "out of reach: wrist centre 50.0 mm from shoulder, min 90.0 mm");
}

TEST_F(Kinematics, EachJointLimitIsReported) {
  // J1: a target behind the robot at azimuth -90 (J1 = -180) with the flip
  // (J1 = 0, reaching over) impossible at this distance.
  Pose5 t;
  t.p_WT = Vector3d(0, -0.500, 0.300);
  IkResult res = solve_ik(model, t, Joints{});
  EXPECT_EQ(res.failure, IkFailure::JointLimit);
  EXPECT_EQ(res.joint, 0);
  EXPECT_EQ(res.message(model), "J1 180.0 deg outside [-150.0, 150.0]");
  // J2: below the table in front needs the shoulder below -30.
  t.p_WT = Vector3d(0, 0.35, -0.05);
  t.pitch = 0;
  res = solve_ik(model, t, Joints{});
  EXPECT_EQ(res.failure, IkFailure::JointLimit);
  EXPECT_EQ(res.joint, 1);
  // J4: the pose of J4 = 100 deg, which no other solution reaches.
  t = tool_pose5(model, deg(0, 30, -20, 100, 0));
  res = solve_ik(model, t, Joints{});
  EXPECT_EQ(res.failure, IkFailure::JointLimit);
  EXPECT_EQ(res.joint, 3);
  EXPECT_GT(res.excess(), 0);
}

TEST_F(Kinematics, TargetOnTheJ1AxisKeepsTheCurrentJ1) {
  // Arm raised 10 deg past vertical, wrist bent forward so that the TCP comes
  // back onto the J1 axis: find that J4 by bisection of the TCP's radius.
  Joints q = deg(37, 99, 0, -30, 10);
  Isometry3d X = tool_pose(model, q);
  double lo = deg_to_rad(-60), hi = 0;
  for (int i = 0; i < 200; ++i) {
    q[3] = 0.5 * (lo + hi);
    X = tool_pose(model, q);
    const Vector3d u(-std::sin(q[0]), std::cos(q[0]), 0);
    (X.translation().dot(u) > 0 ? lo : hi) = q[3];
  }
  ASSERT_LT(X.translation().head<2>().norm(), 1e-12);
  Pose5 t = tool_pose5(model, q);
  t.p_WT.head<2>().setZero();
  const IkResult res = solve_ik(model, t, q);
  ASSERT_TRUE(res.ok()) << res.message(model);
  EXPECT_NEAR(res.q[0], q[0], 1e-12);
  EXPECT_LT((tool_pose(model, res.q).translation() - t.p_WT).norm(), 1e-9);
}

TEST_F(Kinematics, ProjectionIsExactForReachablePoses) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < 5000; ++i) {
    const Joints q = random_joints(rng);
    const Isometry3d X = tool_pose(model, q);
    const Isometry3d P = project_to_5dof(X, q[0]);
    ASSERT_LT((P.translation() - X.translation()).norm(), 1e-15);
    ASSERT_LT(rotation_angle_between(P.linear(), X.linear()), 1e-9);
  }
}

TEST_F(Kinematics, ProjectionIsIdempotentAndLandsInTheArmPlane) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> pos(-0.5, 0.5);
  for (int i = 0; i < 5000; ++i) {
    const Quaterniond quat = Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
    const Isometry3d G = make_pose(Vector3d(pos(rng), pos(rng), 0.3 + pos(rng)), quat.matrix());
    const Isometry3d P = project_to_5dof(G, 0.0);
    const Isometry3d PP = project_to_5dof(P, 0.0);
    ASSERT_LT(rotation_angle_between(P.linear(), PP.linear()), 1e-9);
    ASSERT_LT((P.translation() - G.translation()).norm(), 1e-15);
    ASSERT_TRUE(P.linear().isUnitary(1e-12));
    ASSERT_GT(P.linear().determinant(), 0);
    // The approach axis lies in the vertical plane through the J1 axis and the TCP.
    const Vector3d normal = Vector3d::UnitZ().cross(G.translation()).normalized();
    ASSERT_LT(std::abs(P.linear().col(0).dot(normal)), 1e-12);
    // The result is a pose the 6-DOF IK accepts as in-plane (reachability aside).
    const IkResult res = solve_ik(model, P, Joints{});
    ASSERT_NE(res.failure, IkFailure::NotArmPlane);
  }
}

TEST_F(Kinematics, ProjectionNeverIncreasesTheOrientationError) {
  // The projected pose is at least as close to the goal as the plain in-plane
  // rotation with zero roll.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < 2000; ++i) {
    const Quaterniond quat = Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
    const Isometry3d G = make_pose(Vector3d(0.1, 0.4, 0.2), quat.matrix());
    const Isometry3d P = project_to_5dof(G, 0.0);
    const Matrix3d M = P.linear() * rot_x(0.05);  // a slightly different roll
    EXPECT_LE(rotation_angle_between(P.linear(), G.linear()),
              rotation_angle_between(M, G.linear()) + 1e-12);
  }
}

TEST_F(Kinematics, OffPlanePoseIsRefusedByFullPoseIk) {
  Isometry3d X = tool_pose(model, deg(0, 20, -40, -30, 0));
  X.translation().x() += 0.01;  // 10 mm sideways of the arm plane
  const IkResult res = solve_ik(model, X, Joints{});
  EXPECT_EQ(res.failure, IkFailure::NotArmPlane);
}

}  // namespace
}  // namespace vdt
