#include "vdt/hand/spacemouse.hpp"

#include "vdt/core/error.hpp"

#include <stdexcept>
#include <string>

// Last: libspnav pulls in Xlib, whose macros (None, Bool) clash with C++ names.
#include <spnav.h>

namespace vdt::hand {

namespace {

// libspnav numbers buttons from 0: button 1 is 0, button 2 is 1.
constexpr int kGraspButton = 0;
constexpr int kGripperButton = 1;

}  // namespace

Vector3d spacemouse_to_world(const Vector3d& d) {
  return Vector3d(-d.z(), -d.x(), d.y());
}

SpaceMouseMapper::SpaceMouseMapper(const Isometry3d& X_WP_start, const SpaceMouseParams& params)
    : params_(params), X_WP_(X_WP_start) {
  if (!(params.translation_speed > 0 && params.rotation_speed > 0 && params.full_scale > 0))
    throw InputError({"", 0, "spacemouse"},
                     "the speeds and the full scale must be positive, got translation " +
                         std::to_string(params.translation_speed) + " m/s, rotation " +
                         std::to_string(params.rotation_speed) + " rad/s, full scale " +
                         std::to_string(params.full_scale));
}

void SpaceMouseMapper::set_motion(const int axes[6]) {
  const Vector3d d(axes[0], axes[1], axes[2]);
  const Vector3d r(axes[3], axes[4], axes[5]);
  v_W_ = spacemouse_to_world(d) * (params_.translation_speed / params_.full_scale);
  w_W_ = spacemouse_to_world(r) * (params_.rotation_speed / params_.full_scale);
}

void SpaceMouseMapper::press(int bnum) {
  if (bnum == kGraspButton)
    grasping_ = !grasping_;
  if (bnum == kGripperButton)
    key_pending_ = true;
}

void SpaceMouseMapper::handle(const spnav_event& event) {
  if (event.type == SPNAV_EVENT_MOTION) {
    const int axes[6] = {event.motion.x,  event.motion.y,  event.motion.z,
                         event.motion.rx, event.motion.ry, event.motion.rz};
    set_motion(axes);
  } else if (event.type == SPNAV_EVENT_BUTTON && event.button.press) {
    press(event.button.bnum);
  }
}

HandSample SpaceMouseMapper::sample(double t) {
  // Integrate the rates over the time since the previous sample.
  const double dt = started_ ? std::max(0.0, t - t_) : 0.0;
  started_ = true;
  t_ = t;
  X_WP_.translation() += v_W_ * dt;
  const double angle = w_W_.norm() * dt;
  if (angle > 0) {
    const Matrix3d R = Eigen::AngleAxisd(angle, w_W_.normalized()).toRotationMatrix();
    X_WP_.linear() = R * X_WP_.linear();
  }

  HandSample s;
  s.t = t;
  s.X_WP = X_WP_;
  s.flex_count = kFingerCount;
  for (int i = 0; i < kFingerCount; ++i)
    s.flex[static_cast<size_t>(i)] = grasping_ ? 1.0 : 0.0;
  // Button 2 alternates close and open.
  if (key_pending_) {
    key_pending_ = false;
    gripper_closed_ = !gripper_closed_;
    (gripper_closed_ ? s.grip_close : s.grip_open) = true;
  }
  return s;
}

}  // namespace vdt::hand
