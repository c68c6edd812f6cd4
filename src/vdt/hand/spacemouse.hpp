#pragma once
/// A 6-DoF SpaceMouse (through spacenavd and libspnav) as the operator's hand:
/// the puck's translation and rotation deflections are rates that move the
/// palm, button 1 toggles the grasp gesture, button 2 toggles the gripper key
/// (grip_close, then grip_open, ...). This header holds the pure mapping from
/// libspnav events to hand samples; the source that reads the daemon is
/// opened by open_sample_source("spacemouse...") (sample_source.hpp).
///
/// Device axes (spacenavd): x right, y up, z towards the user. The operator
/// stands behind the robot facing world +x, so device x -> world -y,
/// y -> world +z, z -> world -x (a proper rotation); rotations likewise.

#include "vdt/core/pose.hpp"
#include "vdt/core/units.hpp"
#include "vdt/hand/trace.hpp"

union spnav_event;

namespace vdt::hand {

/// Largest deflection spacenavd reports per axis at its default sensitivity
/// (about +-350 for a SpaceNavigator; spacenavd's own deadzone applies first).
inline constexpr double kSpaceMouseFullScale = 350.0;

/// How fast the palm moves at full deflection.
struct SpaceMouseParams {
  double translation_speed = 0.10;           ///< palm speed at full deflection [m/s]
  double rotation_speed = deg_to_rad(45.0);  ///< turn rate at full deflection [rad/s]
  double full_scale = kSpaceMouseFullScale;  ///< device units of a full deflection
};

/// Turns libspnav events into hand samples. Deterministic: the palm moves by
/// the last reported rates times the time between two samples.
class SpaceMouseMapper {
 public:
  /// The palm starts at X_WP_start (open hand, no key). Throws
  /// InputError (field "spacemouse") for non-positive speeds or scale.
  explicit SpaceMouseMapper(const Isometry3d& X_WP_start = Isometry3d::Identity(),
                            const SpaceMouseParams& params = {});

  /// Takes one event: a motion event sets the rates (until the next one), a
  /// button press toggles (button 1: grasp; button 2: the gripper key); button
  /// releases and other events are ignored.
  void handle(const spnav_event& event);
  /// Sets the rates directly, in device units (x, y, z, rx, ry, rz).
  void set_motion(const int axes[6]);
  /// Toggles as a press of button `bnum` (0-based, libspnav numbering) would.
  void press(int bnum);

  /// The sample at device time `t` [s]: the palm moved by the rates over the
  /// time since the previous sample (none for the first), flex 1 on all five
  /// fingers while grasping else 0, and a key if button 2 was pressed since.
  HandSample sample(double t);

  /// The palm pose now [m].
  const Isometry3d& X_WP() const { return X_WP_; }
  /// Whether button 1 has put the hand in the grasp gesture.
  bool grasping() const { return grasping_; }
  /// Palm velocity [m/s] and angular velocity [rad/s] in world from the last motion event.
  const Vector3d& v_W() const { return v_W_; }
  const Vector3d& w_W() const { return w_W_; }

 private:
  SpaceMouseParams params_;
  Isometry3d X_WP_;
  Vector3d v_W_ = Vector3d::Zero();
  Vector3d w_W_ = Vector3d::Zero();
  bool grasping_ = false;
  bool gripper_closed_ = false;  // the last key sent was grip_close
  bool key_pending_ = false;
  bool started_ = false;
  double t_ = 0;
};

/// Device axes -> world axes (see the header comment).
Vector3d spacemouse_to_world(const Vector3d& d);

}  // namespace vdt::hand
