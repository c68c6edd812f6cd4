#pragma once
/// The one motion rule: where the arm is at any fraction of a segment
/// between two configurations, as the drive unit moves it (docs/movemaster.md).
/// The unit's emulator and importer (its intermediate points of MS / MC), the
/// replay on the simulated cell (sim/motion.hpp's steps), the pictures of a
/// program (viz/program_state) and the physical run (physics/simulate) all
/// take their configurations from here. It lives in `program`, below both
/// `movemaster` (the drive unit's state machine computes the intermediate
/// points with it) and `sim`.

#include "vdt/program/program.hpp"
#include "vdt/robot/kinematics.hpp"

namespace vdt {

/// One segment of motion from q0 to q1: joint interpolation (MO, MJ, MP) or
/// a straight line of the tool centre point (MS, and MC between neighbours).
///
/// A straight segment is the unit's own interpolation of its positions: the
/// TCP moves on the line from p0 to p1 while pitch and roll (the unit's
/// fourth and fifth coordinates) change linearly, so every intermediate point
/// the unit computes lies on it. Its configuration at s is solved by the
/// closed-form IK from the joints linear in s, which makes it a function of
/// s alone: any number of steps, and any step at any time, gives the same
/// configuration at the same fraction.
///
/// The one failure rule: a straight segment whose line leaves the reach (or
/// the joint ranges) cannot be followed; `at` then returns the IK failure,
/// and the caller reports it as a problem (verification's `unreachable`)
/// and stops there. No caller changes the path instead.
class MotionSegment {
 public:
  /// `robot` must outlive the segment. q0, q1 [rad].
  MotionSegment(const RobotModel& robot, const Joints& q0, const Joints& q1, Motion motion);

  /// The configuration at fraction s of the segment (clamped to [0, 1]):
  /// q0 at 0, q1 at 1 exactly. Fails only inside a straight segment that
  /// cannot be followed there.
  IkResult at(double s) const;

  const Joints& start() const { return q0_; }
  const Joints& end() const { return q1_; }
  Motion motion() const { return motion_; }
  /// The tool's pose at the ends [m, rad] (p_WT, pitch, roll).
  const Pose5& start_pose() const { return pose0_; }
  const Pose5& end_pose() const { return pose1_; }
  /// The straight line's tool pose at fraction s (not solved) [m, rad].
  Pose5 line_pose(double s) const;

 private:
  const RobotModel* robot_;
  Joints q0_, q1_;
  Motion motion_;
  Pose5 pose0_, pose1_;
};

}  // namespace vdt
