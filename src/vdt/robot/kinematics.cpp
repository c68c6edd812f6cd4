#include "vdt/robot/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "vdt/core/units.hpp"
#include "vdt/robot/arm_kinematics.hpp"
#include "vdt/robot/arm_model.hpp"

namespace vdt {

namespace {

constexpr double kHalfPi = 0.5 * kPi;
/// Below this horizontal distance [m] a point counts as on the J1 axis.
constexpr double kOnAxis = 1e-9;
/// Tolerance for a 6-DOF pose to count as lying in the arm plane [m, rad].
constexpr double kPlaneTol = 1e-6;

Vector3d azimuth_dir(double azimuth) {
  return {std::cos(azimuth), std::sin(azimuth), 0.0};
}

// Wraps an angle [rad] that lies within one turn of (-pi, pi] back into it;
// cheaper than wrap_angle on the IK's hot path.
inline double wrap_near(double a) {
  if (a > kPi)
    return a - 2 * kPi;
  if (a <= -kPi)
    return a + 2 * kPi;
  return a;
}

// Solves the arm in its vertical plane (paper section 3.1, Fig. 5) for a TCP at
// signed radial distance r_T from the J1 axis along the arm's azimuth and
// height z_T, with the given pitch (and its cosine and sine) and roll.
//
// Departure from the paper: eqs. (1)-(3) and (6)-(8) are kept in substance
// (wrist centre = TCP minus L3 along the approach; law of cosines for the
// elbow), but the wrist angle is not assembled from eqs. (9)-(11), which mix
// lengths with squared lengths (A^2 + L2 - L1, A^2 + z'^2 - B) and divide by
// sin(theta5). Instead J4 = pitch - J2 - J3 follows from pitch = J2 + J3 + J4.
// J2 is measured from the horizontal with atan2, so it stays valid for targets
// below the shoulder and behind the J1 axis, where eq. (7)'s acos loses the sign.
IkResult solve_arm(const ArmDimensions& d, const Joints& lower, const Joints& upper, double j1,
                   double r_T, double z_T, double pitch, double cos_pitch, double sin_pitch,
                   double roll) {
  IkResult res;
  const double L1 = d.upper_arm, L2 = d.forearm, L3 = d.wrist_to_tcp();
  // Wrist centre in the arm plane, relative to the shoulder (eqs. 1-3).
  const double r_w = r_T - L3 * cos_pitch;
  const double h_w = z_T - L3 * sin_pitch - d.shoulder_height;
  const double D2 = r_w * r_w + h_w * h_w;  // eq. (4), squared
  const double max_reach = L1 + L2, min_reach = std::abs(L1 - L2);
  res.q[0] = wrap_angle(j1);
  res.q[4] = wrap_angle(roll);
  if (D2 > max_reach * max_reach * (1 + 1e-12) || D2 < min_reach * min_reach * (1 - 1e-12)) {
    res.failure = IkFailure::OutOfReach;
    res.value = std::sqrt(D2);
    res.limit_low = min_reach;
    res.limit_high = max_reach;
    return res;
  }
  // Elbow by the law of cosines (eq. 8); J3 <= 0 is the elbow-up branch, the
  // only one inside J3's range.
  const double c3 = std::clamp((D2 - L1 * L1 - L2 * L2) / (2 * L1 * L2), -1.0, 1.0);
  const double s3 = -std::sqrt(1 - c3 * c3);
  const double j3 = -std::acos(c3);
  // J2 = atan2(h_w, r_w) - atan2(L2 s3, L1 + L2 c3), as one atan2 of the difference.
  const double x2 = L1 + L2 * c3, y2 = L2 * s3;
  const double j2 = std::atan2(h_w * x2 - r_w * y2, r_w * x2 + h_w * y2);
  res.q[1] = j2;
  res.q[2] = j3;
  res.q[3] = wrap_near(wrap_near(pitch - j2) - j3);
  for (int j = 0; j < kNumJoints; ++j) {
    if (res.q[j] < lower[j] - 1e-12 || res.q[j] > upper[j] + 1e-12) {
      res.failure = IkFailure::JointLimit;
      res.joint = j;
      res.value = res.q[j];
      res.limit_low = lower[j];
      res.limit_high = upper[j];
      return res;
    }
  }
  return res;
}

double joint_distance(const Joints& a, const Joints& b) {
  double s = 0;
  for (int j = 0; j < kNumJoints; ++j) {
    const double dq = wrap_angle(a[j] - b[j]);
    s += dq * dq;
  }
  return s;
}

// Of two candidate solutions, the valid one nearest `current`; the first's
// failure when neither is valid.
IkResult pick(const IkResult& a, const IkResult& b, const Joints& current) {
  if (a.ok() && b.ok())
    return joint_distance(a.q, current) <= joint_distance(b.q, current) ? a : b;
  if (b.ok())
    return b;
  return a;
}

}  // namespace

double arm_azimuth(double j1) {
  return kHalfPi - j1;
}

double j1_for_azimuth(double azimuth) {
  return wrap_angle(kHalfPi - azimuth);
}

double IkResult::excess() const {
  switch (failure) {
    case IkFailure::OutOfReach:
    case IkFailure::JointLimit:
      return value > limit_high ? value - limit_high : limit_low - value;
    case IkFailure::NoSolution:
      return value;
    case IkFailure::NotArmPlane:
      return value;
    case IkFailure::None:
      break;
  }
  return 0;
}

std::string IkResult::message(const RobotModel& model) const {
  char buf[160];
  switch (failure) {
    case IkFailure::None:
      return "ok";
    case IkFailure::OutOfReach:
      if (value > limit_high)
        std::snprintf(buf, sizeof buf,
                      "out of reach: wrist centre %.1f mm from shoulder, max %.1f mm",
                      m_to_mm(value), m_to_mm(limit_high));
      else
        std::snprintf(buf, sizeof buf,
                      "out of reach: wrist centre %.1f mm from shoulder, min %.1f mm",
                      m_to_mm(value), m_to_mm(limit_low));
      return buf;
    case IkFailure::JointLimit:
      std::snprintf(buf, sizeof buf, "%s %.1f deg outside [%.1f, %.1f]",
                    model.joint_names[joint].c_str(), rad_to_deg(value), rad_to_deg(limit_low),
                    rad_to_deg(limit_high));
      return buf;
    case IkFailure::NoSolution:
      std::snprintf(buf, sizeof buf,
                    "no solution within the joint limits: the nearest found is %.3f mm and "
                    "%.3f deg from the target",
                    m_to_mm(value), rad_to_deg(limit_low));
      return buf;
    case IkFailure::NotArmPlane:
      std::snprintf(buf, sizeof buf,
                    "not a 5-DOF pose: %.3g off the arm plane (project it with project_to_5dof)",
                    value);
      return buf;
  }
  return "unknown";
}

Matrix3d tool_rotation(double j1, double pitch, double roll) {
  // Rz(90 deg - J1) * Ry(-pitch) * Rx(roll), multiplied out.
  const double ca = std::sin(j1), sa = std::cos(j1);  // cos, sin of 90 deg - J1
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cr = std::cos(roll), sr = std::sin(roll);
  Matrix3d R;
  R << ca * cp, -ca * sp * sr - sa * cr, -ca * sp * cr + sa * sr,  //
      sa * cp, -sa * sp * sr + ca * cr, -sa * sp * cr - ca * sr,   //
      sp, cp * sr, cp * cr;
  return R;
}

namespace {

// T in W for any chain: the components from the hand up to the root.
Isometry3d chain_tool_pose(const RobotModel& model, const Joints& q) {
  Isometry3d X = model.X_FT();
  for (int k = model.hand_index; k >= 0; k = model.components[k].parent) {
    const Component& c = model.components[k];
    Isometry3d X_PL = c.X_PL0;
    if (c.joint == JointType::Revolute)
      X_PL.rotate(Eigen::AngleAxisd(q[c.joint_index], c.axis));
    else if (c.joint == JointType::Prismatic)
      X_PL.translate(q[c.joint_index] * c.axis);
    X = X_PL * X;
  }
  return X;
}

// This thread's solver for `arm`, built once per description (teaching asks
// at every sample, a straight segment at every step): its chain and
// workspace are reused. The weak pointer tells a description that has gone
// from a new one at the same address.
ArmIkSolver& solver_for(const std::shared_ptr<const ArmDescription>& arm) {
  thread_local std::weak_ptr<const ArmDescription> built_for;
  thread_local std::unique_ptr<ArmIkSolver> solver;
  if (!solver || built_for.lock() != arm) {
    solver = std::make_unique<ArmIkSolver>(*arm);
    built_for = arm;
  }
  return *solver;
}

// Numeric IK of any chain (robot/arm_kinematics.hpp) for T at X_WT.
IkResult numeric_ik(const RobotModel& model, const Isometry3d& X_WT, const Joints& current) {
  ArmJoints seed(model.dof());
  for (int j = 0; j < model.dof(); ++j)
    seed[j] = current.size() == size_t(model.dof()) ? current[j] : model.home[j];
  const ArmIkResult r = solver_for(model.arm).solve(tool_link_pose(model, X_WT), seed);
  IkResult res;
  res.q = model.zero_joints();
  for (int j = 0; j < model.dof(); ++j)
    res.q[j] = r.q[j];
  if (!r.ok()) {
    res.failure = IkFailure::NoSolution;
    res.value = r.position_error;
    res.limit_low = r.rotation_error;
  }
  return res;
}

}  // namespace

double tool_path_bound(const RobotModel& model, const Joints& q0, const Joints& q1) {
  if (!model.closed_form())
    return INFINITY;
  const ArmDimensions& d = model.dims;
  const double reach = d.upper_arm + d.forearm + d.wrist_to_tcp();
  const std::array<double, kNumJoints> lever{reach, reach, d.forearm + d.wrist_to_tcp(),
                                             d.wrist_to_tcp(), 0.0};
  double bound = 0;
  for (int j = 0; j < kNumJoints; ++j)
    bound += std::abs(q1[j] - q0[j]) * lever[j];
  return bound;
}

Isometry3d X_TH(const RobotModel& model) {
  return make_pose(Vector3d(-model.X_FT().translation().norm(), 0, 0));
}

Isometry3d tool_pose(const RobotModel& model, const Joints& q) {
  if (!model.closed_form())
    return chain_tool_pose(model, q);
  const ArmDimensions& d = model.dims;
  // Wrist centre and TCP in the arm's vertical plane.
  const double a2 = q[1], a3 = q[1] + q[2], pitch = q[1] + q[2] + q[3];
  const double r =
      d.upper_arm * std::cos(a2) + d.forearm * std::cos(a3) + d.wrist_to_tcp() * std::cos(pitch);
  const double z = d.shoulder_height + d.upper_arm * std::sin(a2) + d.forearm * std::sin(a3) +
                   d.wrist_to_tcp() * std::sin(pitch);
  const Vector3d p = r * azimuth_dir(arm_azimuth(q[0])) + Vector3d(0, 0, z);
  return make_pose(p, tool_rotation(q[0], pitch, q[4]));
}

Pose5 tool_pose5(const RobotModel& model, const Joints& q) {
  Pose5 pose;
  const Isometry3d X_WT = tool_pose(model, q);
  pose.p_WT = X_WT.translation();
  pose.quaternion = Quaterniond(X_WT.linear());
  if (!model.closed_form()) {
    // R = Rz(azimuth) Ry(-pitch) Rx(roll): pitch from the approach's height, roll from the last row.
    const Matrix3d& R = X_WT.linear();
    pose.pitch = std::asin(std::clamp(R(2, 0), -1.0, 1.0));
    pose.roll = std::atan2(R(2, 1), R(2, 2));
    return pose;
  }
  pose.pitch = wrap_angle(q[1] + q[2] + q[3]);
  pose.roll = wrap_angle(q[4]);
  return pose;
}

void forward_kinematics(const RobotModel& model, const Joints& q, double opening,
                        RobotFrames& frames) {
  const double half = 0.5 * opening;
  forward_kinematics(model, q, std::array<double, 2>{half, half}, frames);
}

void forward_kinematics(const RobotModel& model, const Joints& q,
                        const std::array<double, 2>& finger_travel, RobotFrames& frames) {
  const double half_max = 0.5 * model.max_opening;
  for (size_t i = 0; i < model.components.size(); ++i) {
    const Component& c = model.components[i];
    Isometry3d X_PL = c.X_PL0;
    // Joint motion in the component frame.
    if (c.joint == JointType::Revolute)
      X_PL.rotate(Eigen::AngleAxisd(q[c.joint_index], c.axis));
    else if (c.joint == JointType::Finger)
      X_PL.translate(
          std::clamp(finger_travel[i == static_cast<size_t>(model.finger_index[0]) ? 0 : 1], 0.0,
                     half_max) *
          c.axis);
    frames.X_WL[i] = c.parent < 0 ? X_PL : frames.X_WL[c.parent] * X_PL;
  }
  frames.X_WT = frames.X_WL[model.hand_index] * model.X_FT();
}

IkResult solve_ik(const RobotModel& model, const Pose5& target, const Joints& current) {
  if (!model.closed_form()) {
    // The drive unit's pose for any arm: approach in the vertical plane through the TCP.
    const Vector3d& t = target.p_WT;
    const double azimuth = std::hypot(t.x(), t.y()) > kOnAxis ? std::atan2(t.y(), t.x()) : 0.0;
    return numeric_ik(model, make_pose(t, tool_rotation(j1_for_azimuth(azimuth), target.pitch,
                                                         target.roll)),
                      current);
  }
  const Vector3d& p = target.p_WT;
  const double rho = std::hypot(p.x(), p.y());
  // Facing the target's azimuth (r_T = rho), or reaching over the base (r_T = -rho);
  // on the J1 axis the azimuth is undefined and the current J1 is kept.
  const double j1 = rho > kOnAxis ? j1_for_azimuth(std::atan2(p.y(), p.x())) : current[0];
  const double cp = std::cos(target.pitch), sp = std::sin(target.pitch);
  const IkResult facing = solve_arm(model.dims, model.lower, model.upper, j1, rho, p.z(),
                                    target.pitch, cp, sp, target.roll);
  // Reaching over needs the wrist centre within reach on the far side; skip
  // the solve when it is plainly not (the common case).
  const double r_w_over = -rho - model.dims.wrist_to_tcp() * cp;
  const double reach = model.dims.upper_arm + model.dims.forearm;
  if (std::abs(r_w_over) > reach * (1 + 1e-9))
    return facing;
  const IkResult over = solve_arm(model.dims, model.lower, model.upper, j1 - kPi, -rho, p.z(),
                                  target.pitch, cp, sp, target.roll);
  return pick(facing, over, current);
}

IkResult solve_ik(const RobotModel& model, const Isometry3d& X_WT, const Joints& current) {
  if (!model.closed_form())
    return numeric_ik(model, X_WT, current);
  const Matrix3d& R = X_WT.linear();
  const Vector3d p = X_WT.translation();
  const Vector3d approach = R.col(0);
  // The arm's azimuth: the approach's horizontal direction, else the TCP's
  // horizontal direction, else the current one.
  double azimuth;
  if (approach.head<2>().norm() > kOnAxis)
    azimuth = std::atan2(approach.y(), approach.x());
  else if (p.head<2>().norm() > kOnAxis)
    azimuth = std::atan2(p.y(), p.x());
  else
    azimuth = arm_azimuth(current[0]);

  // Two descriptions of the same pose: azimuth az with pitch p, and az + pi
  // with pitch pi - p and roll + pi (the arm reaching over its base).
  IkResult candidates[2];
  for (int k = 0; k < 2; ++k) {
    const double az = azimuth + k * kPi;
    const Matrix3d M = rot_z(az).transpose() * R;  // = Ry(-pitch) * Rx(roll) in the plane
    const Vector3d u = azimuth_dir(az);
    const double lateral = u.x() * p.y() - u.y() * p.x();
    IkResult& res = candidates[k];
    if (std::abs(M(1, 0)) > kPlaneTol || std::abs(lateral) > kPlaneTol) {
      res.failure = IkFailure::NotArmPlane;
      res.value = std::max(std::abs(M(1, 0)), std::abs(lateral));
      continue;
    }
    const double pitch = std::atan2(M(2, 0), M(0, 0));
    const double roll = std::atan2(-M(1, 2), M(1, 1));
    res = solve_arm(model.dims, model.lower, model.upper, j1_for_azimuth(az), u.dot(p), p.z(),
                    pitch, M(0, 0), M(2, 0), roll);
  }
  return pick(candidates[0], candidates[1], current);
}

Isometry3d project_to_5dof(const Isometry3d& X_WT_goal, double current_j1) {
  const Matrix3d& G = X_WT_goal.linear();
  const Vector3d p = X_WT_goal.translation();
  const Vector3d a = G.col(0);
  // The vertical plane through the J1 axis and the target, as its horizontal unit u.
  Vector3d u;
  if (p.head<2>().norm() > kOnAxis)
    u = Vector3d(p.x(), p.y(), 0).normalized();
  else if (a.head<2>().norm() > kOnAxis)
    u = Vector3d(a.x(), a.y(), 0).normalized();
  else
    u = azimuth_dir(arm_azimuth(current_j1));
  // Approach axis projected into the plane; a horizontal approach across the
  // plane has no projection, and then the arm points along u.
  Vector3d x = a.dot(u) * u + a.z() * Vector3d::UnitZ();
  x = x.norm() > 1e-9 ? Vector3d(x.normalized()) : u;
  // Roll about it: the rotation whose y and z best match the goal's.
  const Vector3d y0 = Vector3d::UnitZ().cross(u);  // lateral axis, normal to the plane
  const Vector3d z0 = x.cross(y0);
  const Vector3d gy = G.col(1), gz = G.col(2);
  const double roll = std::atan2(gy.dot(z0) - gz.dot(y0), gy.dot(y0) + gz.dot(z0));
  const double c = std::cos(roll), s = std::sin(roll);
  Matrix3d R;
  R.col(0) = x;
  R.col(1) = c * y0 + s * z0;
  R.col(2) = -s * y0 + c * z0;
  return make_pose(p, R);
}

}  // namespace vdt
