#pragma once
/// Rigid transforms and the orientation conventions used at the boundaries.
/// Poses are Eigen::Isometry3d named in monogram notation (docs/notation.md):
/// X_WB is the pose of frame B in frame W.

#include <Eigen/Geometry>

namespace vdt {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

/// Rotation about the x, y or z axis by `angle` [rad].
Matrix3d rot_x(double angle);
Matrix3d rot_y(double angle);
Matrix3d rot_z(double angle);

/// Roll-pitch-yaw [rad] about the frame's own (moving) axes: roll about x
/// first, then pitch about the new y, then yaw about the new z, so
/// R = Rx(roll) * Ry(pitch) * Rz(yaw). The scene file's "rpy" uses it.
Matrix3d rpy_to_matrix(const Vector3d& rpy);

/// Inverse of rpy_to_matrix; pitch in [-pi/2, pi/2].
Vector3d matrix_to_rpy(const Matrix3d& R);

/// Pose from a translation and a rotation matrix.
Isometry3d make_pose(const Vector3d& p, const Matrix3d& R = Matrix3d::Identity());

/// Angle [rad] of the rotation R_A^T * R_B, in [0, pi].
double rotation_angle_between(const Matrix3d& R_A, const Matrix3d& R_B);

}  // namespace vdt
