#pragma once
/// Refinement of a taught program: drops the waypoints that the path does not
/// need, by Ramer-Douglas-Peucker over the tool pose -- TCP position and
/// orientation together -- while keeping every point that carries meaning
/// (gripper events, changes of what is held, of the opening or of the motion
/// kind, the first and the last).

#include <functional>

#include "vdt/core/units.hpp"
#include "vdt/program/program.hpp"

namespace vdt {

/// Tolerances of the refinement.
struct RefineOptions {
  double tolerance_m = 0.001;              ///< largest TCP distance from the chord [m]
  double tolerance_rad = deg_to_rad(1.0);  ///< largest rotation from the chord's slerp [rad]
};

/// Whether the arm may move directly from waypoint `from` to waypoint `to`
/// (indices into `program.waypoints`, from < to) by the motion of `to`: free of
/// collisions and within the joint ranges. Supplied by the caller.
using ShortcutCheck = std::function<bool(const Program& program, int from, int to)>;

/// What refine_program produced.
struct RefineResult {
  Program program;        ///< the refined program; events' indices remapped
  int points_before = 0;  ///< waypoints of the input
  int points_after = 0;   ///< waypoints kept
  double max_deviation_m =
      0;  ///< largest TCP distance of a removed point from its final segment [m]
  double max_deviation_rad =
      0;  ///< largest rotation of a removed point from its segment's slerp [rad]
};

/// Refines `program`. The waypoints are split into pieces at the points that
/// must stay (the first and the last, each gripper event's waypoint, and both
/// waypoints around a change of `held`, of the opening by more than 1 um or of
/// `motion`); each piece is refined by RDP with an explicit stack. A point is
/// kept when its distance from the chord (point to segment) exceeds
/// tolerance_m or its rotation from the slerp of the chord's end rotations, at
/// the point's projection parameter, exceeds tolerance_rad. When all points of
/// a chord are within tolerance but `check` refuses the shortcut, the farthest
/// point is kept anyway. "Farthest" is the largest score
/// max(d^2 / tolerance_m^2, sin^2(a/2) / sin^2(tolerance_rad/2)) for distance d
/// and angle a: each term is 1 exactly at its tolerance, and the angle is
/// carried as sin^2(a/2) so the scan needs no inverse trigonometry. A null
/// `check` accepts every shortcut. The result
/// refines to itself again (idempotent) when `check` depends only on the poses.
RefineResult refine_program(const Program& program, const RefineOptions& options = {},
                            const ShortcutCheck& check = {});

/// A ShortcutCheck that accepts a shortcut when the joint-interpolated motion
/// between the two waypoints stays within the joint ranges of `model`. The
/// ranges are a box, so this holds exactly when both ends lie within them.
/// Copies the ranges it needs; `model` need not outlive the check.
ShortcutCheck joint_range_check(const RobotModel& model);

}  // namespace vdt
