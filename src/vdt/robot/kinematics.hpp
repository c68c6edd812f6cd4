#pragma once
/// Forward and closed-form inverse kinematics of the RV-M1 (paper section 3.1,
/// derived anew: the paper's eqs. 9-11 contain typos), and the projection of
/// any 6-DOF goal onto the poses a 5-axis arm can take. All functions are pure
/// and allocate nothing.

#include <string>
#include <vector>

#include "vdt/robot/robot_model.hpp"

namespace vdt {

/// A tool pose in the drive unit's form: TCP position, pitch and roll.
struct Pose5 {
  Vector3d p_WT = Vector3d::Zero();  ///< tool centre point in W [m]
  double pitch = 0;                  ///< approach axis above horizontal, J2 + J3 + J4 [rad]
  double roll = 0;                   ///< rotation about the approach axis, J5 [rad]
  /// The full orientation of T in W (tool_pose5 fills it; the closed-form IK
  /// of a Pose5 target reads only pitch and roll).
  Quaterniond quaternion = Quaterniond::Identity();
};

/// World poses of every component, indexed like RobotModel::components.
/// Size it once with `resize(model)`; forward_kinematics then allocates nothing.
struct RobotFrames {
  std::vector<Isometry3d> X_WL;
  Isometry3d X_WT = Isometry3d::Identity();  ///< tool centre point

  void resize(const RobotModel& model) { X_WL.resize(model.components.size()); }
};

/// Forward kinematics of every component frame for joints q [rad] and gripper
/// opening [m] (clamped to [0, max_opening]). `frames` must be sized for `model`.
void forward_kinematics(const RobotModel& model, const Joints& q, double opening,
                        RobotFrames& frames);

/// The same with each finger's travel from the centre given apart [m]
/// (finger_index order: left, right), each clamped to [0, max_opening / 2].
void forward_kinematics(const RobotModel& model, const Joints& q,
                        const std::array<double, 2>& finger_travel, RobotFrames& frames);

/// Pose of the tool centre point T in W: closed form for the RV-M1, along the
/// chain for any other arm.
Isometry3d tool_pose(const RobotModel& model, const Joints& q);

/// An upper bound on the length of the TCP's path [m] for a joint move from
/// q0 to q1: each joint's change times the TCP's greatest distance from its
/// axis, from the closed form's arm dimensions (J1 and J2 see the whole arm,
/// J3 the forearm and wrist, J4 the wrist, and the TCP lies on J5's axis).
/// INFINITY for any other arm: it knows no such bound (measure by FK).
double tool_path_bound(const RobotModel& model, const Joints& q0, const Joints& q1);

/// The hand frame H in T: the RV-M1's convention for where the operator's
/// palm goes (x the approach, z normal to the fingers' plane), T moved back
/// along the approach to the flange. For the RV-M1 H is its hand frame F; for
/// any arm the tool link's frame turned as T is (robot/arm_model.hpp).
Isometry3d X_TH(const RobotModel& model);

/// The arm's azimuth [rad] (direction of its vertical plane, from +X
/// counter-clockwise) for waist angle J1 [rad]: 90 deg - J1, because a
/// positive J1 turns the arm clockwise seen from above, from +Y towards +X,
/// as on the drive unit (docs/notation.md).
double arm_azimuth(double j1);

/// The waist angle J1 [rad] that points the arm along `azimuth` [rad]:
/// 90 deg - azimuth, wrapped to (-pi, pi].
double j1_for_azimuth(double azimuth);

/// Rotation R_WT for waist angle J1, pitch and roll [rad]:
/// Rz(90 deg - J1) * Ry(-pitch) * Rx(roll).
Matrix3d tool_rotation(double j1, double pitch, double roll);

/// The drive unit's pose of the tool: TCP position, pitch = J2+J3+J4 and roll = J5,
/// both wrapped to (-pi, pi].
Pose5 tool_pose5(const RobotModel& model, const Joints& q);

/// Why an inverse-kinematics query failed.
enum class IkFailure {
  None,         ///< solved
  OutOfReach,   ///< the wrist centre is too far from (or too close to) the shoulder
  JointLimit,   ///< a joint of the only elbow-up solution lies outside its range
  NotArmPlane,  ///< (6-DOF input) the pose is not one a 5-axis arm can take
  NoSolution,   ///< (numeric IK, any arm) no seed converged within the joint limits
};

/// Result of an inverse-kinematics query. On failure `q` holds the computed
/// (invalid) angles as far as they were found, and the detail fields say what
/// failed and by how much.
struct IkResult {
  IkFailure failure = IkFailure::None;
  Joints q{};
  int joint = -1;         ///< JointLimit: 0..4 for J1..J5
  double value = 0;       ///< JointLimit: the joint's value [rad]; OutOfReach: wrist distance [m];
                          ///< NoSolution: the nearest configuration's position error [m]
  double limit_low = 0;   ///< JointLimit: the range [rad]; OutOfReach: min reach [m];
                          ///< NoSolution: its rotation error [rad]
  double limit_high = 0;  ///< JointLimit: the range [rad]; OutOfReach: max reach [m]

  bool ok() const { return failure == IkFailure::None; }
  /// How far the failing quantity lies outside its bound [rad or m]; 0 when ok.
  double excess() const;
  /// One-line reason in millimetres and degrees, e.g.
  /// "out of reach: wrist centre 437.5 mm from shoulder, max 410.0 mm" or
  /// "J3 -118.2 deg outside [-110.0, 0.0]".
  std::string message(const RobotModel& model) const;
};

/// Inverse kinematics for a drive-unit pose. The arm can face the target's
/// azimuth or reach over its base to the opposite side; of the solutions
/// within all ranges the one nearest `current` is returned. A target on the J1
/// axis keeps the current J1. On failure the reason of the direct (facing)
/// solution is returned.
IkResult solve_ik(const RobotModel& model, const Pose5& target, const Joints& current);

/// Any arm other than the RV-M1 (RobotModel::closed_form() false) is solved
/// numerically for the full pose (robot/arm_kinematics.hpp), the solution
/// nearest `current` within the limits, NoSolution when none is found; a
/// Pose5 target then means the approach in the vertical plane through the TCP.
/// Inverse kinematics for a full tool pose that a 5-axis arm can take (e.g.
/// the output of project_to_5dof): the arm's azimuth is read from the approach
/// axis, or from the position when the approach is vertical, or kept from
/// `current` when both are undefined. A pose off the arm plane by more than
/// 1e-6 m or 1e-6 rad fails with NotArmPlane.
IkResult solve_ik(const RobotModel& model, const Isometry3d& X_WT, const Joints& current);

/// The 5-DOF projection: the pose nearest X_WT_goal that the arm can take.
/// The position is kept; the approach axis (x of T) is projected into the
/// vertical plane through the J1 axis and the target; the roll about it is
/// the one that best matches the goal's y and z axes. When the target lies on
/// the J1 axis the plane is taken from the goal's approach axis, or from
/// `current_j1` [rad] when that is vertical too. Idempotent, and exact for
/// poses the arm can take.
Isometry3d project_to_5dof(const Isometry3d& X_WT_goal, double current_j1);

}  // namespace vdt
