#include "orbit_camera.hpp"

#include <algorithm>
#include <cmath>

namespace vdt::gui {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadPerPixel = 0.3 * kPi / 180.0;
constexpr double kMinPitch = -89.0 * kPi / 180.0;
constexpr double kMaxPitch = 0.5 * kPi;

// Unit vector from the target towards the eye.
Eigen::Vector3d eye_direction(double yaw, double pitch) {
  return {std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch)};
}

}  // namespace

void OrbitCamera::look_like(const render::Camera& camera) {
  const Eigen::Vector3d d = camera.eye - camera.target;
  target = camera.target;
  distance = std::max(d.norm(), 1e-3);
  fov_y = camera.fov_y;
  pitch = std::asin(std::clamp(d.z() / distance, -1.0, 1.0));
  // Straight down: the yaw follows from the image's up (up = -(cos yaw, sin yaw) there).
  const double horizontal = std::hypot(d.x(), d.y());
  yaw = horizontal > 1e-9 * distance ? std::atan2(d.y(), d.x())
                                     : std::atan2(-camera.up.y(), -camera.up.x());
  pitch = std::clamp(pitch, kMinPitch, kMaxPitch);
}

void OrbitCamera::set_view(render::CameraView view, const Eigen::AlignedBox3d& box_W,
                           double aspect) {
  look_like(render::camera_preset(view, box_W, aspect));
}

void OrbitCamera::orbit(double dx, double dy) {
  // Dragging right turns the scene right (the eye goes left), dragging down lifts the eye.
  yaw -= dx * kRadPerPixel;
  pitch = std::clamp(pitch + dy * kRadPerPixel, kMinPitch, kMaxPitch);
}

void OrbitCamera::pan(double dx, double dy, int height) {
  if (height <= 0)
    return;
  const render::Camera c = camera();
  const Eigen::Matrix3d R_WC = c.X_WC().linear();
  const double m_per_px = 2.0 * distance * std::tan(0.5 * fov_y) / height;
  // The scene follows the cursor: the target moves against the drag.
  target -= R_WC * Eigen::Vector3d(dx * m_per_px, -dy * m_per_px, 0.0);
}

void OrbitCamera::zoom(double notches) {
  distance = std::max(1e-3, distance * std::pow(0.9, notches));
}

render::Camera OrbitCamera::camera() const {
  render::Camera c;
  c.target = target;
  c.eye = target + distance * eye_direction(yaw, pitch);
  // Up: the line of sight turned up by 90 deg in its vertical plane.
  c.up = Eigen::Vector3d(-std::sin(pitch) * std::cos(yaw), -std::sin(pitch) * std::sin(yaw),
                         std::cos(pitch));
  c.fov_y = fov_y;
  c.near = std::max(0.005, 0.01 * distance);
  c.far = distance + 20.0;
  return c;
}

}  // namespace vdt::gui
