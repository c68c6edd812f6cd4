#include "vdt/core/pose.hpp"

#include <algorithm>
#include <cmath>

#include "vdt/core/units.hpp"

namespace vdt {

double wrap_angle(double angle) {
  double a = std::remainder(angle, 2.0 * kPi);  // in [-pi, pi]
  if (a <= -kPi)
    a += 2.0 * kPi;
  return a;
}

Matrix3d rot_x(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Matrix3d R;
  R << 1, 0, 0, 0, c, -s, 0, s, c;
  return R;
}

Matrix3d rot_y(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Matrix3d R;
  R << c, 0, s, 0, 1, 0, -s, 0, c;
  return R;
}

Matrix3d rot_z(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Matrix3d R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}

Matrix3d rpy_to_matrix(const Vector3d& rpy) {
  return rot_x(rpy.x()) * rot_y(rpy.y()) * rot_z(rpy.z());
}

Vector3d matrix_to_rpy(const Matrix3d& R) {
  // R = Rx(a) Ry(b) Rz(c): R(0,2) = sin b, R(1,2) = -sin a cos b, R(2,2) = cos a cos b,
  // R(0,0) = cos b cos c, R(0,1) = -cos b sin c.
  const double sb = std::clamp(R(0, 2), -1.0, 1.0);
  const double b = std::asin(sb);
  double a, c;
  if (std::abs(sb) < 1.0 - 1e-12) {
    a = std::atan2(-R(1, 2), R(2, 2));
    c = std::atan2(-R(0, 1), R(0, 0));
  } else {
    // Gimbal lock: only a +- c is defined; put it all in a.
    c = 0.0;
    a = std::atan2(R(2, 1), R(1, 1));
  }
  return {a, b, c};
}

Isometry3d make_pose(const Vector3d& p, const Matrix3d& R) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

double rotation_angle_between(const Matrix3d& R_A, const Matrix3d& R_B) {
  const Matrix3d R = R_A.transpose() * R_B;
  // Robust form of acos((trace - 1) / 2) near 0 and pi.
  const Vector3d axis_sin(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  return std::atan2(0.5 * axis_sin.norm(), 0.5 * (R.trace() - 1.0));
}

}  // namespace vdt
