#pragma once
/// Kinematics of any arm read from its URDF (robot/arm.hpp): forward
/// kinematics of every link, and a numeric inverse kinematics for full 6-D tool
/// targets (damped least squares with joint limits, several seeds, the solution
/// nearest the current joints, a reason when it fails). The RV-M1 keeps its
/// closed form (robot/kinematics.hpp). Pure functions; with the workspaces
/// sized once, nothing is allocated per call.

#include <string>
#include <vector>

#include "vdt/robot/arm.hpp"

namespace vdt {

/// Joint values of an arm's chain Q1..QN [rad for revolute and continuous, m for prismatic].
/// Fixed capacity (kMaxArmJoints, the 1 to 12), so a solve that copies
/// seeds and results allocates nothing.
using ArmJoints = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxArmJoints, 1>;

/// World poses of every link, indexed like ArmDescription::links (the root
/// link's frame is the world frame W). Size it once with `resize`.
struct ArmFrames {
  std::vector<Isometry3d> X_WL;
  std::vector<double> joint_values;  ///< every joint's value, fingers and mimic joints included
  void resize(const ArmDescription& arm) {
    X_WL.resize(arm.links.size());
    joint_values.resize(arm.joints.size());
  }
};

/// Forward kinematics of every link for chain joints `q` (size dof()) and the
/// gripper's opening [m] (each finger joint at its share, clamped to its range;
/// mimic joints follow their joint). `frames` must be sized for `arm`.
void arm_forward_kinematics(const ArmDescription& arm, const ArmJoints& q, double opening,
                            ArmFrames& frames);

/// The tool link's pose in W for chain joints `q`.
Isometry3d arm_tool_pose(const ArmDescription& arm, const ArmJoints& q);

/// Whether `q` lies within every chain joint's limits (with `slack` allowed).
bool arm_within_limits(const ArmDescription& arm, const ArmJoints& q, double slack = 0);

/// Why a numeric inverse-kinematics query failed.
enum class ArmIkFailure {
  None,        ///< solved within the tolerances
  NoSolution,  ///< no seed converged within the joint limits (out of reach, or limits in the way)
};

/// Tolerances and effort of the numeric solver.
struct ArmIkOptions {
  double position_tolerance = 1e-7;  ///< [m]: 0.0001 mm, ten times inside the CLI's 0.001 mm
  double rotation_tolerance = 1e-7;  ///< [rad]: well inside the CLI's 0.001 deg
  int max_iterations = 60;           ///< per seed
  int seeds = 24;                    ///< the current joints, then seeded random ones
  unsigned seed = 1;                 ///< of the random seeds, so an answer repeats bit for bit
};

/// Result of a numeric IK query: on failure `q` is the best configuration found.
struct ArmIkResult {
  ArmIkFailure failure = ArmIkFailure::None;
  ArmJoints q;
  double position_error = 0;  ///< [m] of `q`
  double rotation_error = 0;  ///< [rad] of `q`
  int seeds_tried = 0;

  bool ok() const { return failure == ArmIkFailure::None; }
  /// One-line reason in millimetres and degrees.
  std::string message() const;
};

/// A reusable workspace for arm_solve_ik (the chain in compact form and the
/// solver's matrices), so a query allocates nothing.
class ArmIkSolver {
 public:
  explicit ArmIkSolver(const ArmDescription& arm, ArmIkOptions options = {});

  /// The joints that put the tool link at X_WT_target, within the limits and
  /// nearest `current` of the solutions found: the seed `current` first, then
  /// random seeds until one converges.
  ArmIkResult solve(const Isometry3d& X_WT_target, const ArmJoints& current);

  /// The tool pose for chain joints `q` (the compact chain's FK).
  Isometry3d tool_pose(const ArmJoints& q) const;

 private:
  struct Step {
    Isometry3d X_before;  ///< fixed transform from the previous moving frame to this joint's frame
    Vector3d axis;
    bool prismatic;
    double lower, upper;
  };
  bool descend(const Isometry3d& X_WT_target, ArmJoints& q);
  void jacobian(const ArmJoints& q, Isometry3d& X_WT);
  void wrap_near(ArmJoints& q, const ArmJoints& reference) const;

  std::vector<Step> steps_;
  Isometry3d X_last_tool_;  ///< from the last joint's moving frame to the tool link
  ArmIkOptions options_;
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxArmJoints> J_;  ///< 6 x dof, fixed capacity
  Eigen::Matrix<double, 6, 6> JJt_;
  std::vector<Isometry3d> X_joint_;  ///< world frame of each joint after its motion
};

/// One-shot form of ArmIkSolver::solve.
ArmIkResult arm_solve_ik(const ArmDescription& arm, const Isometry3d& X_WT_target,
                         const ArmJoints& current, const ArmIkOptions& options = {});

}  // namespace vdt
