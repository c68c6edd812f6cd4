#include "operator_input.hpp"

#include <cmath>

namespace vdt::gui {

OperatorInput::OperatorInput(const Isometry3d& X_WP, const PalmDriveSettings& settings)
    : settings_(settings), X_WP_(X_WP) {}

void OperatorInput::drag(double dx, double dy, const render::Camera& camera, int height) {
  // Metres per pixel at the palm's depth along the line of sight.
  const Isometry3d X_WC = camera.X_WC();
  const Vector3d p_CP = X_WC.inverse() * X_WP_.translation();
  const double depth = -p_CP.z();
  if (depth <= 0 || height <= 0)
    return;
  const double m_per_px = 2.0 * depth * std::tan(0.5 * camera.fov_y) / height;
  // Image x right is C's x, image y down is C's -y.
  const Vector3d d_W = X_WC.linear() * Vector3d(dx * m_per_px, -dy * m_per_px, 0.0);
  move(d_W);
}

void OperatorInput::turn(double dx, double dy, const render::Camera& camera) {
  const Matrix3d R_WC = camera.X_WC().linear();
  // Horizontal drag turns about the view's up axis, vertical about its right axis.
  turn_world(R_WC.col(1), dx * settings_.turn_per_pixel);
  turn_world(R_WC.col(0), dy * settings_.turn_per_pixel);
}

void OperatorInput::push(double notches, const render::Camera& camera) {
  // C looks along its -z.
  const Vector3d forward_W = -camera.X_WC().linear().col(2);
  move(forward_W * (notches * settings_.wheel_step));
}

void OperatorInput::move(const Vector3d& d_W) {
  X_WP_.translation() += d_W;
}

void OperatorInput::turn_world(const Vector3d& axis_W, double angle) {
  if (angle == 0 || axis_W.norm() == 0)
    return;
  X_WP_.linear() =
      Eigen::AngleAxisd(angle, axis_W.normalized()).toRotationMatrix() * X_WP_.linear();
}

hand::HandSample OperatorInput::next_sample() {
  // The clock counts frames from its origin so many frames do not accumulate rounding.
  ++frames_;
  ++ticks_;
  t_ = t0_ + static_cast<double>(ticks_) * kFramePeriod;
  hand::HandSample s;
  s.t = t_;
  s.X_WP = X_WP_;
  s.flex_count = hand::kFingerCount;
  const double flex = grasping() ? 1.0 : 0.0;
  for (int i = 0; i < hand::kFingerCount; ++i)
    s.flex[i] = flex;
  s.grip_close = close_;
  s.grip_open = open_;
  close_ = open_ = false;
  return s;
}

}  // namespace vdt::gui
