#pragma once
/// Verification by replay (paper: teaching and verification both happen in
/// the virtual space). A program is replayed as the real robot would move
/// between its points — joint interpolation in small steps (straight TCP
/// lines for straight segments) — with gripper events grasping and releasing
/// by the teaching rules; joint ranges, collisions, dropped or floating parts
/// and the scene's goals are checked.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vdt/program/program.hpp"
#include "vdt/teach/gripper.hpp"
#include "vdt/world/scene.hpp"

namespace vdt {

/// Settings of a replay.
struct VerifyOptions {
  double max_step = 0.001;                ///< largest TCP travel between checked configurations [m]
  double max_joint_step = 0.00872664626;  ///< largest joint change between them [rad] (0.5 deg)
  double grip_speed = 0.040;              ///< gripper speed [m/s], as in teaching
  double penetration_tolerance =
      1e-5;                         ///< deeper overlaps are collisions [m]; shallower is contact
  double drop_tolerance = 0.005;    ///< a released part falling further is "dropped" [m]
  double resting_tolerance = 1e-4;  ///< a part this close to its support rests on it [m]
};

/// One problem found.
struct VerifyProblem {
  std::string kind;   ///< "joint_limit", "unreachable", "collision", "dropped", "floating", "grasp"
  double t = 0;       ///< program time [s]
  int waypoint = -1;  ///< waypoint index reached or moved towards
  std::vector<std::string> parts;  ///< parts involved (components, objects, "table")
  double value = 0;                ///< penetration, fall or distance [m]; joint excess [rad]
  std::string message;             ///< one line in mm and degrees
};

/// One goal's verdict.
struct GoalResult {
  Goal goal;
  bool met = false;
  double error = 0;    ///< the measured error [m] (centring, axis offset, gap or position)
  std::string detail;  ///< one line in mm
};

/// The outcome of a replay.
struct VerifyReport {
  bool ok() const;
  long configurations_checked = 0;
  std::vector<VerifyProblem> problems;
  std::vector<GoalResult> goals;
  std::vector<Isometry3d> final_object_poses;  ///< per scene object [m]
};

/// Replays `program` in `scene` with `robot`. Pure with respect to its inputs.
VerifyReport verify_program(const Program& program, const Scene& scene, const RobotModel& robot,
                            const VerifyOptions& options = {});

/// Checks the scene's goals for objects at the given poses (used by replay
/// and by teaching's summary). `world` must hold those poses.
std::vector<GoalResult> check_goals(const Scene& scene, const CollisionWorld& world,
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
