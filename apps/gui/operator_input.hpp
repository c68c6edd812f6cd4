#pragma once
/// The operator's hand without a data glove: the mouse and keyboard drive a
/// palm pose X_WP and a grasp gesture, and each frame turns them into one
/// hand-sensor sample on a simulated clock (never the wall clock, so a
/// scripted run repeats bit for bit). Lengths [m], angles [rad], time [s].

#include "vdt/core/pose.hpp"
#include "vdt/core/units.hpp"
#include "vdt/hand/trace.hpp"
#include "vdt/render/camera.hpp"

namespace vdt::gui {

/// Simulated time between two frames, and so between two samples [s].
inline constexpr double kFramePeriod = 1.0 / 60.0;

/// How far a mouse gesture moves or turns the palm.
struct PalmDriveSettings {
  double wheel_step = 0.005;  ///< palm travel along the line of sight per wheel notch [m]
  double turn_per_pixel = deg_to_rad(0.4);  ///< Shift+drag turn [rad / pixel]
};

/// The palm pose, the grasp gesture and the gripper keys, and the clock that
/// stamps the samples made from them.
class OperatorInput {
 public:
  explicit OperatorInput(const Isometry3d& X_WP = Isometry3d::Identity(),
                         const PalmDriveSettings& settings = {});

  /// Moves the palm in the view plane of `camera` by a drag of (dx, dy)
  /// pixels (x right, y down) in a viewport `height` pixels high, so that the
  /// palm's centre stays under the cursor (the scale is taken at the palm's
  /// depth). Nothing happens when the palm is behind the camera.
  void drag(double dx, double dy, const render::Camera& camera, int height);
  /// Turns the palm about its centre: dx about the camera's up axis, dy about
  /// its right axis, settings.turn_per_pixel per pixel.
  void turn(double dx, double dy, const render::Camera& camera);
  /// Moves the palm along the line of sight by `notches` wheel notches
  /// (positive: away from the camera) of settings.wheel_step each.
  void push(double notches, const render::Camera& camera);
  /// Moves the palm by d_W [m] in the world.
  void move(const Vector3d& d_W);
  /// Turns the palm about its centre by `angle` [rad] about the world axis `axis_W`.
  void turn_world(const Vector3d& axis_W, double angle);
  /// Puts the palm at X_WP.
  void set_palm(const Isometry3d& X_WP) { X_WP_ = X_WP; }
  const Isometry3d& X_WP() const { return X_WP_; }

  /// The grasp gesture is made while the key (Space) or the button (right) is held.
  void set_grasp_key(bool held) { grasp_key_ = held; }
  void set_grasp_button(bool held) { grasp_button_ = held; }
  bool grasping() const { return grasp_key_ || grasp_button_; }
  /// grip_close / grip_open in the next sample only.
  void press_close() { close_ = true; }
  void press_open() { open_ = true; }

  /// The sample of the next frame: t advanced by kFramePeriod, the palm pose,
  /// flex 1.0 on all five fingers while grasping else 0.0, and the keys
  /// pressed since the last sample (then cleared).
  hand::HandSample next_sample();
  /// Time of the last sample made [s] (0 before the first).
  double time() const { return t_; }
  /// Continues the clock from `t` [s] (after a trace was played).
  void set_time(double t) {
    t_ = t0_ = t;
    ticks_ = 0;
  }
  /// Frames made so far.
  long frames() const { return frames_; }

 private:
  PalmDriveSettings settings_;
  Isometry3d X_WP_;
  bool grasp_key_ = false, grasp_button_ = false;
  bool close_ = false, open_ = false;
  double t_ = 0;
  double t0_ = 0;    // clock origin (set_time)
  long ticks_ = 0;   // samples since t0_: t = t0_ + ticks_ * kFramePeriod, no drift
  long frames_ = 0;  // samples made in all
};

}  // namespace vdt::gui
