#include "vdt/render/camera.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "vdt/core/error.hpp"
#include "vdt/core/units.hpp"

namespace vdt::render {
namespace {

// Unit vectors of C in W for a camera at `eye` looking at `target`.
struct CameraAxes {
  Eigen::Vector3d x_W;  // right
  Eigen::Vector3d y_W;  // up in the image
  Eigen::Vector3d z_W;  // backwards, from the target towards the eye
};

CameraAxes camera_axes(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                       const Eigen::Vector3d& up) {
  const Eigen::Vector3d back = eye - target;
  if (!(back.norm() > 1e-12)) {
    std::ostringstream message;
    message << "Camera: eye and target coincide at (" << eye.transpose() << ") m";
    throw std::invalid_argument(message.str());
  }
  const Eigen::Vector3d z_W = back.normalized();
  const Eigen::Vector3d right = up.cross(z_W);
  if (!(right.norm() > 1e-9 * up.norm()) || !(up.norm() > 0.0)) {
    std::ostringstream message;
    message << "Camera: up (" << up.transpose() << ") is parallel to the line of sight ("
            << -z_W.transpose() << ")";
    throw std::invalid_argument(message.str());
  }
  const Eigen::Vector3d x_W = right.normalized();
  return {x_W, z_W.cross(x_W), z_W};
}

// Throws vdt::InputError for the "camera" field with the offending text quoted.
[[noreturn]] void throw_camera_error(std::string_view text, const std::string& reason) {
  throw InputError(InputLocation{"", 0, "camera"},
                   "bad camera \"" + std::string(text) + "\": " + reason);
}

// Strips spaces and tabs at both ends.
std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) {
    return {};
  }
  const auto last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

// Default near/far for a camera whose target is `distance` [m] away.
void set_clip_range(Camera& camera, double distance, double depth_of_scene) {
  camera.near = std::max(1e-3, 0.02 * distance);
  camera.far = std::max(10.0 * distance, distance + 4.0 * depth_of_scene) + 1.0;
}

}  // namespace

Eigen::Isometry3d Camera::X_WC() const {
  const CameraAxes axes = camera_axes(eye, target, up);
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear().col(0) = axes.x_W;
  X_WC.linear().col(1) = axes.y_W;
  X_WC.linear().col(2) = axes.z_W;
  X_WC.translation() = eye;
  return X_WC;
}

Eigen::Matrix4d Camera::view_matrix() const {
  return X_WC().inverse().matrix();
}

Eigen::Matrix4d Camera::projection_matrix(double aspect) const {
  if (!(fov_y > 0.0 && fov_y < kPi) || !(near > 0.0) || !(far > near) || !(aspect > 0.0) ||
      !std::isfinite(far) || !std::isfinite(aspect)) {
    std::ostringstream message;
    message << "Camera: need 0 < fov_y < pi, 0 < near < far, aspect > 0; got fov_y " << fov_y
            << " rad, near " << near << " m, far " << far << " m, aspect " << aspect;
    throw std::invalid_argument(message.str());
  }
  // Standard OpenGL perspective (gluPerspective).
  const double f = 1.0 / std::tan(0.5 * fov_y);
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = f / aspect;
  P(1, 1) = f;
  P(2, 2) = (far + near) / (near - far);
  P(2, 3) = 2.0 * far * near / (near - far);
  P(3, 2) = -1.0;
  return P;
}

std::optional<Eigen::Vector2d> Camera::project_to_pixel(const Eigen::Vector3d& p_WQ, int width,
                                                        int height) const {
  const Eigen::Vector4d p_clip =
      projection_matrix(static_cast<double>(width) / height) * view_matrix() * p_WQ.homogeneous();
  // w is the distance in front of the eye.
  if (!(p_clip.w() >= near)) {
    return std::nullopt;
  }
  const double x_ndc = p_clip.x() / p_clip.w();
  const double y_ndc = p_clip.y() / p_clip.w();
  return Eigen::Vector2d(0.5 * (x_ndc + 1.0) * width, 0.5 * (1.0 - y_ndc) * height);
}

CameraView parse_camera_view(std::string_view name) {
  if (name == "front")
    return CameraView::kFront;
  if (name == "side")
    return CameraView::kSide;
  if (name == "top")
    return CameraView::kTop;
  if (name == "iso")
    return CameraView::kIso;
  throw_camera_error(name, "not a view name (front, side, top, iso) nor \"x,y,z,tx,ty,tz\" in mm");
}

Camera camera_preset(CameraView view, const Eigen::AlignedBox3d& box_W, double aspect,
                     double fill) {
  if (box_W.isEmpty() || !box_W.min().allFinite() || !box_W.max().allFinite()) {
    throw std::invalid_argument("camera_preset: the box to frame is empty or not finite");
  }
  if (!(aspect > 0.0) || !std::isfinite(aspect) || !(fill > 0.0 && fill <= 1.0)) {
    throw std::invalid_argument("camera_preset: need aspect > 0 and 0 < fill <= 1, got aspect " +
                                std::to_string(aspect) + ", fill " + std::to_string(fill));
  }

  // Direction from the target towards the eye, and the image's up, per view.
  Camera camera;
  Eigen::Vector3d back_W = Eigen::Vector3d::UnitZ();
  switch (view) {
    case CameraView::kFront:
      back_W = Eigen::Vector3d(0.0, 1.0, 0.25);
      break;
    case CameraView::kSide:
      back_W = Eigen::Vector3d(1.0, 0.0, 0.25);
      break;
    case CameraView::kTop:
      back_W = Eigen::Vector3d::UnitZ();
      camera.up = Eigen::Vector3d::UnitY();
      break;
    case CameraView::kIso:
      back_W = Eigen::Vector3d(1.0, 1.0, 0.9);
      break;
  }
  const Eigen::Vector3d center_W = box_W.center();
  const CameraAxes axes = camera_axes(center_W + back_W.normalized(), center_W, camera.up);

  // Smallest distance D of the eye from the centre such that every corner q
  // (relative to the centre, in C axes: x, y, z) satisfies
  // |x| <= tan_x (D - z) and |y| <= tan_y (D - z).
  const double tan_y = fill * std::tan(0.5 * camera.fov_y);
  const double tan_x = tan_y * aspect;
  double distance = 0.0;
  double z_max = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d p_WQ = box_W.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner));
    const Eigen::Vector3d q = p_WQ - center_W;
    const double x = q.dot(axes.x_W);
    const double y = q.dot(axes.y_W);
    const double z = q.dot(axes.z_W);
    distance = std::max({distance, z + std::abs(x) / tan_x, z + std::abs(y) / tan_y});
    z_max = std::max(z_max, z);
  }
  // A point-like box still needs some distance.
  distance = std::max(distance, z_max + 0.05);

  camera.target = center_W;
  camera.eye = center_W + distance * axes.z_W;
  const double diagonal = box_W.diagonal().norm();
  set_clip_range(camera, distance, diagonal);
  camera.near = std::min(camera.near, 0.5 * (distance - z_max));
  return camera;
}

Camera parse_camera_mm(std::string_view text) {
  // Split at commas into exactly six numbers.
  std::array<double, 6> values{};
  std::size_t count = 0;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = text.find(',', begin);
    const std::string_view item = trim(text.substr(
        begin, comma == std::string_view::npos ? std::string_view::npos : comma - begin));
    if (count == values.size()) {
      throw_camera_error(text, "expected 6 comma-separated numbers x,y,z,tx,ty,tz [mm], got more");
    }
    double value = 0.0;
    const auto [end, error] = std::from_chars(item.data(), item.data() + item.size(), value);
    if (item.empty() || error != std::errc() || end != item.data() + item.size() ||
        !std::isfinite(value)) {
      throw_camera_error(text, "item " + std::to_string(count + 1) + " (\"" + std::string(item) +
                                   "\") is not a finite number; expected x,y,z,tx,ty,tz [mm]");
    }
    values[count++] = value;
    if (comma == std::string_view::npos) {
      break;
    }
    begin = comma + 1;
  }
  if (count != values.size()) {
    throw_camera_error(text, "expected 6 comma-separated numbers x,y,z,tx,ty,tz [mm], got " +
                                 std::to_string(count));
  }

  // Millimetres at the boundary, metres inside.
  Camera camera;
  camera.eye = Eigen::Vector3d(mm_to_m(values[0]), mm_to_m(values[1]), mm_to_m(values[2]));
  camera.target = Eigen::Vector3d(mm_to_m(values[3]), mm_to_m(values[4]), mm_to_m(values[5]));
  const Eigen::Vector3d sight = camera.target - camera.eye;
  if (!(sight.norm() > 1e-9)) {
    throw_camera_error(text, "eye and target coincide");
  }
  // A vertical line of sight cannot use +Z as the image's up.
  if (sight.normalized().cross(Eigen::Vector3d::UnitZ()).norm() < 1e-6) {
    camera.up = Eigen::Vector3d::UnitY();
  }
  set_clip_range(camera, sight.norm(), sight.norm());
  return camera;
}

Camera parse_camera(std::string_view text, const Eigen::AlignedBox3d& box_W, double aspect) {
  const std::string_view trimmed = trim(text);
  if (trimmed.find(',') != std::string_view::npos) {
    return parse_camera_mm(trimmed);
  }
  return camera_preset(parse_camera_view(trimmed), box_W, aspect);
}

}  // namespace vdt::render
