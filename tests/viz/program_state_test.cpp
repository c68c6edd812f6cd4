#include "vdt/viz/program_state.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "vdt/core/error.hpp"
#include "vdt/core/units.hpp"
#include "vdt/program/timing.hpp"
#include "vdt/verify/verify.hpp"
#include "viz_test_util.hpp"

namespace vdt::viz {
namespace {

class ProgramState : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = load_scene(test::default_scene_path());
    robot_ = load_scene_robot(scene_);
    // Start, go down to object2 and grasp it (GC), swing it, let go (GO), return.
    const Joints q0 = scene_.initial_joints;
    const IkResult down =
        solve_ik(robot_, Pose5{Vector3d(0.25, 0.25, 0.010), -kPi / 2, kPi / 4}, q0);
    ASSERT_TRUE(down.ok());
    const Joints q1 = down.q;
    Joints q2 = q1;
    q2[0] += 0.5;
    add(0.0, q0, 0.06, "");
    add(1.0, q1, 0.06, "");
    add(2.0, q1, 0.02, "object2");
    add(4.0, q2, 0.02, "object2");
    add(5.0, q2, 0.06, "");
    add(6.0, q0, 0.06, "");
    program_.events.push_back({2.0, 2, GripperAction::Close, "object2"});
    program_.events.push_back({5.0, 4, GripperAction::Open, "object2"});
  }
  void add(double t, const Joints& q, double opening, const std::string& held) {
    Waypoint w;
    w.t = t;
    w.q = q;
    w.pose = tool_pose5(robot_, q);
    w.opening = opening;
    w.held = held;
    program_.waypoints.push_back(w);
  }

  Scene scene_;
  RobotModel robot_;
  Program program_;
  std::vector<Isometry3d> X_WO_;
};

TEST_F(ProgramState, InterpolatesJointsAndRunsTheGripperEvents) {
  const ProgramInstant at = program_state_at(robot_, program_, scene_, 1.5, X_WO_);
  EXPECT_EQ(at.segment, 1);
  for (int k = 0; k < kNumJoints; ++k)
    EXPECT_NEAR(at.q[k], program_.waypoints[1].q[k], 1e-12);  // q1 -> q1
  // Before the GC at waypoint 2 the fingers are fully open (the waypoints'
  // openings are not interpolated: GC and GO act at their waypoints).
  EXPECT_NEAR(at.finger_travel[0], 0.5 * robot_.max_opening, 1e-12);
  EXPECT_NEAR(at.finger_travel[1], 0.5 * robot_.max_opening, 1e-12);
  EXPECT_EQ(at.held, -1);

  const ProgramInstant mid = program_state_at(robot_, program_, scene_, 3.0, X_WO_);
  EXPECT_NEAR(mid.q[0], program_.waypoints[2].q[0] + 0.25, 1e-12);
  // Closed on the 20 mm cube: each finger stopped about 10 mm (and more, on its edges) from T.
  EXPECT_LT(mid.finger_travel[0], 0.5 * robot_.max_opening);
  EXPECT_GT(mid.finger_travel[0], 0.009);
  // The ends are exact.
  const ProgramInstant last = program_state_at(robot_, program_, scene_, 6.0, X_WO_);
  EXPECT_EQ(last.q, scene_.initial_joints);
  EXPECT_EQ(last.segment, 5);
  const ProgramInstant first = program_state_at(robot_, program_, scene_, 0.0, X_WO_);
  EXPECT_EQ(first.q, scene_.initial_joints);
  EXPECT_EQ(last.held, -1);
  EXPECT_NEAR(last.finger_travel[0], 0.5 * robot_.max_opening, 1e-12);
}

TEST_F(ProgramState, AStraightSegmentTheArmCannotFollowStopsWhereVerificationStops) {
  // An MS from one side of the base to the other: its line passes over the
  // J1 axis, out of reach. The picture follows the line as verification's
  // steps do and stops at the last one it reaches (verification reports the
  // segment unreachable); it never swaps the line for a joint move.
  Program p = program_;
  p.events.clear();
  p.waypoints.resize(2);
  const IkResult far =
      solve_ik(robot_, Pose5{Vector3d(-0.25, -0.25, 0.010), -kPi / 2, kPi / 4}, Joints{});
  ASSERT_TRUE(far.ok());
  add(2.0, far.q, 0.06, "");
  program_.waypoints.back().motion = Motion::Straight;
  p.waypoints.push_back(program_.waypoints.back());
  const VerifyReport report = verify_program(p, scene_, robot_);
  EXPECT_TRUE(std::any_of(report.problems.begin(), report.problems.end(),
                          [](const Problem& q) { return q.kind == ProblemKind::Unreachable; }));
  Joints last_reached = p.waypoints[1].q;
  double stop_s = 0;
  for_each_motion_step(robot_, p.waypoints[1].q, far.q, Motion::Straight, {},
                       [&](const Joints& q, double s) {
                         last_reached = q;
                         stop_s = s;
                         return true;
                       });
  ASSERT_LT(stop_s, 1.0);
  const ProgramInstant before = program_state_at(robot_, p, scene_, 1.0 + 0.5 * stop_s, X_WO_);
  EXPECT_TRUE(before.stopped.empty());
  const Pose5 on_line = tool_pose5(robot_, before.q);
  const Vector3d a = p.waypoints[1].pose.p_WT, b = p.waypoints[2].pose.p_WT;
  EXPECT_LT((on_line.p_WT - (a + 0.5 * stop_s * (b - a))).norm(), 1e-9);
  const ProgramInstant after = program_state_at(robot_, p, scene_, 1.9, X_WO_);
  EXPECT_EQ(after.q, last_reached);
  EXPECT_NE(after.stopped.find("straight line leaves the reach"), std::string::npos)
      << after.stopped;
}

TEST_F(ProgramState, HeldObjectRidesWithTheGripperAndStaysWhereLeft) {
  program_state_at(robot_, program_, scene_, 0.5, X_WO_);
  ASSERT_EQ(X_WO_.size(), 2u);
  EXPECT_TRUE(X_WO_[1].isApprox(scene_.objects[1].X_WO));
  // From the GC at t = 2 on, object2 keeps its pose in T.
  const Isometry3d X_TO =
      tool_pose(robot_, program_.waypoints[2].q).inverse() * scene_.objects[1].X_WO;
  const ProgramInstant at = program_state_at(robot_, program_, scene_, 3.0, X_WO_);
  EXPECT_EQ(at.held, 1);
  EXPECT_TRUE(X_WO_[1].isApprox(tool_pose(robot_, at.q) * X_TO, 1e-12));
  EXPECT_TRUE(X_WO_[0].isApprox(scene_.objects[0].X_WO));
  // Released at t = 5 on the table: it stays where the arm left it.
  const Isometry3d X_WO_left = tool_pose(robot_, program_.waypoints[3].q) * X_TO;
  program_state_at(robot_, program_, scene_, 5.5, X_WO_);
  EXPECT_TRUE(X_WO_[1].isApprox(X_WO_left, 1e-12));
  EXPECT_GT((X_WO_[1].translation() - scene_.objects[1].X_WO.translation()).norm(), 0.05);
}

TEST_F(ProgramState, RefusesTimesOutsideAndUnknownObjects) {
  for (double t : {-0.1, 6.01, std::nan("")}) {
    try {
      program_state_at(robot_, program_, scene_, t, X_WO_);
      ADD_FAILURE() << "no error for t = " << t;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().field, "--time");
      EXPECT_NE(std::string(e.what()).find("[0, 6] s"), std::string::npos) << e.what();
    }
  }
  Program empty = program_;
  empty.waypoints.clear();
  EXPECT_THROW(program_state_at(robot_, empty, scene_, 0, X_WO_), InputError);
  program_.waypoints[2].held = "nothing";
  try {
    program_state_at(robot_, program_, scene_, 3, X_WO_);
    ADD_FAILURE() << "no error for an unknown held object";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().field, "waypoints[2].held");
    EXPECT_NE(std::string(e.what()).find("nothing"), std::string::npos);
  }
}

TEST_F(ProgramState, TheStepperGivesWhatProgramStateAtGivesForwardsAndBack) {
  ProgramStepper stepper(robot_, program_, scene_);
  std::vector<Isometry3d> X_WO;
  for (const double t : {0.0, 0.5, 1.5, 2.0, 3.0, 4.5, 6.0, 3.5, 1.0, 5.5, 5.6, 2.5}) {
    const ProgramInstant a = stepper.at(t, X_WO);
    const ProgramInstant b = program_state_at(robot_, program_, scene_, t, X_WO_);
    EXPECT_EQ(a.q, b.q) << t;
    EXPECT_EQ(a.held, b.held) << t;
    EXPECT_EQ(a.segment, b.segment) << t;
    EXPECT_EQ(a.finger_travel, b.finger_travel) << t;
    ASSERT_EQ(X_WO.size(), X_WO_.size());
    for (size_t k = 0; k < X_WO.size(); ++k)
      EXPECT_TRUE(X_WO[k].isApprox(X_WO_[k], 1e-12)) << t << " object " << k;
  }
  EXPECT_THROW(stepper.at(7.0, X_WO), InputError);
}

TEST_F(ProgramState, TheUnitClockRunsTheProgramAtTheUnitsSpeeds) {
  for (const int speed : {0, 5, 9}) {
    const UnitClock clock(program_, speed);
    EXPECT_EQ(clock.speed(), speed);
    // The unit's duration, as unit_program_duration adds it up.
    EXPECT_NEAR(clock.end(), unit_program_duration(program_, speed), 1e-12) << speed;
    EXPECT_EQ(clock.arrival(0), 0.0);
    // Waypoints at their arrivals; the GC at waypoint 2 holds the arm there
    // for the close and the dwell; time only goes forwards.
    const int n = static_cast<int>(program_.waypoints.size());
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(clock.unit_time(program_.waypoints[i].t), clock.arrival(i), 1e-12);
      // (A move of no length, q1 -> q1, takes no time: its two ends share one arrival.)
      const bool shared = (i > 0 && clock.arrival(i - 1) == clock.arrival(i)) ||
                          (i + 1 < n && clock.arrival(i + 1) == clock.arrival(i));
      if (!shared) {
        EXPECT_NEAR(clock.program_time(clock.arrival(i)), program_.waypoints[i].t, 1e-12) << i;
      }
    }
    EXPECT_NEAR(clock.arrival(3) - clock.arrival(2),
                kUnitCloseTime + 0.5 +
                    unit_joint_move_time(program_.waypoints[2].q, program_.waypoints[3].q, speed),
                1e-12);
    EXPECT_EQ(clock.program_time(clock.arrival(2) + 0.5 * kUnitCloseTime), 2.0);
    double last_t = -1;
    for (double u = 0; u <= clock.end(); u += 0.01) {
      const double t = clock.program_time(u);
      EXPECT_GE(t, last_t);
      last_t = t;
      // Back and forth within a move is the identity.
      if (t > program_.waypoints.front().t && t < program_.waypoints.back().t) {
        EXPECT_NEAR(clock.program_time(clock.unit_time(t)), t, 1e-9) << u;
      }
    }
    EXPECT_EQ(clock.program_time(-1), 0.0);
    EXPECT_EQ(clock.program_time(clock.end() + 1), 6.0);
  }
  // A slower unit takes longer.
  EXPECT_GT(UnitClock(program_, 0).end(), UnitClock(program_, 9).end());
}

TEST_F(ProgramState, HandOnRobotTouchesTheRobotsHandAsABindingNeeds) {
  RobotFrames frames;
  frames.resize(robot_);
  forward_kinematics(robot_, scene_.initial_joints, 0.06, frames);
  const hand::HandPose hand = hand_on_robot(robot_, frames);
  // The palm's box meets the robot hand's box (the binding test of the session).
  const Geometry& g = robot_.components[robot_.hand_index].geometry.front();
  const Isometry3d X_WG = frames.X_WL[robot_.hand_index] * g.X_LG;
  const Vector3d e = X_WG.linear().cwiseAbs() * g.half_extents();
  const Eigen::AlignedBox3d hand_box(X_WG.translation() - e, X_WG.translation() + e);
  EXPECT_TRUE(hand::palm_box_world(hand).intersects(hand_box));
  // It holds the -z face: the palm's centre lies outside the robot hand's box
  // below it, the palm facing it (P's -z along F's +z).
  const Vector3d p_G = X_WG.inverse() * hand.X_WG[hand::kPalmPart].translation();
  EXPECT_LT(p_G.z(), -g.half_extents().z());
  const Vector3d z_P = hand.X_WG[hand::kPalmPart].linear().col(2);
  EXPECT_LT(z_P.dot(X_WG.linear().col(2)), -0.99);
}

}  // namespace
}  // namespace vdt::viz
