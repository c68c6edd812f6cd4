#pragma once
/// Verification by replay (paper: teaching and verification both happen in
/// the virtual space). A program is replayed as the real robot would move
/// between its points — joint interpolation in small steps (straight TCP
/// lines for straight segments) — with gripper events grasping and releasing
/// by the rules of sim/ (the ones teaching applies); joint ranges, collisions, dropped or floating
/// parts and the scene's goals are checked.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vdt/sim/checks.hpp"
#include "vdt/sim/motion.hpp"

namespace vdt {

/// Settings of a replay.
struct VerifyOptions {
  double max_step = kMotionMaxStep;             ///< largest TCP travel between checks [m]
  double max_joint_step = kMotionMaxJointStep;  ///< largest joint change between them [rad]
  /// The gripper's speed, both fingers together [m/s]; 0: the robot's
  /// (RobotModel::finger_speed). Its check step is sim's finger_step_at.
  double grip_speed = 0;
  double penetration_tolerance = kPenetrationTolerance;  ///< deeper overlaps are collisions [m]
  double drop_tolerance = kDropTolerance;  ///< a released part falling further is "dropped" [m]
  double resting_tolerance =
      kRestingTolerance;  ///< a part this close to its support rests on it [m]
};

/// One problem found (sim's Problem: one vocabulary for teaching and verification).
using VerifyProblem = Problem;

/// The outcome of a replay.
struct VerifyReport {
  bool ok() const;
  long configurations_checked = 0;
  std::vector<VerifyProblem> problems;
  std::vector<GoalResult> goals;
  std::vector<Isometry3d> final_object_poses;  ///< per scene object [m]
};

/// The gripper's step sizes a replay with `options` closes the jaws with:
/// finger_step_at the options' grip speed, or the robot's.
GripperOptions verify_gripper_options(const RobotModel& robot, const VerifyOptions& options);

/// Replays `program` in `scene` with `robot`. Pure with respect to its inputs.
VerifyReport verify_program(const Program& program, const Scene& scene, const RobotModel& robot,
                            const VerifyOptions& options = {});

/// A refinement shortcut check (see refine.hpp) that replays the shortcut
/// from waypoint `from` to `to` as verification would, in the world as it is
/// at `from` (objects moved by earlier events, the part then held): true when
/// it stays in the joint ranges and collides with nothing.
std::function<bool(const Program&, int, int)> replay_shortcut_check(
    const Program& program, const Scene& scene, const RobotModel& robot,
    const VerifyOptions& options = {});

/// The report as JSON (mm, degrees).
nlohmann::ordered_json report_to_json(const VerifyReport& report, const Scene& scene);

}  // namespace vdt
