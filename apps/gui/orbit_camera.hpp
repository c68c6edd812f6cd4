#pragma once
/// The view's camera: orbits about a target point, pans, zooms and jumps to
/// the renderer's named views. Positions in W [m], angles [rad].

#include <Eigen/Geometry>

#include "vdt/render/camera.hpp"

namespace vdt::gui {

/// A camera at `distance` from `target`, in the direction given by `yaw`
/// (about +Z from +X) and `pitch` (above the horizontal).
class OrbitCamera {
 public:
  /// Takes the eye and target of `camera` (its fov too).
  void look_like(const render::Camera& camera);
  /// Jumps to a named view framed on `box_W` (as render::camera_preset).
  void set_view(render::CameraView view, const Eigen::AlignedBox3d& box_W, double aspect);
  /// Orbits by a drag of (dx, dy) pixels: 0.3 deg per pixel; the pitch stays
  /// within [-89, 90] deg.
  void orbit(double dx, double dy);
  /// Moves eye and target together by a drag of (dx, dy) pixels in a
  /// viewport `height` pixels high, so the target stays under the cursor.
  void pan(double dx, double dy, int height);
  /// Moves towards the target by `notches` wheel notches (10 % each; positive: nearer).
  void zoom(double notches);

  /// The render camera. Its up vector is perpendicular to the line of sight,
  /// so even the straight-down view is well defined.
  render::Camera camera() const;

  Eigen::Vector3d target{0.0, 0.2, 0.1};  ///< point looked at [m]
  double yaw = 1.0;                       ///< [rad]
  double pitch = 0.5;                     ///< [rad]
  double distance = 1.5;                  ///< eye to target [m], > 0
  double fov_y = 0.6981317007977318;      ///< vertical field of view [rad]
};

}  // namespace vdt::gui
