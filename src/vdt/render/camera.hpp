#pragma once
/// A pinhole camera looking from an eye point at a target point, framing
/// presets and the parser for the "x,y,z,tx,ty,tz" command-line form.
///
/// Camera frame C follows OpenGL: origin at the eye, x to the right of the
/// image, y up in the image, z pointing backwards (the camera looks along -z).
/// Pixel coordinates have their origin at the top-left corner of the image,
/// x to the right, y down, in pixels; pixel (i, j) covers [i, i+1) x [j, j+1).

#include <optional>
#include <string_view>

#include <Eigen/Geometry>

namespace vdt::render {

/// Perspective camera; positions in W [m], world Z up.
struct Camera {
  Eigen::Vector3d eye{0.0, 1.6, 0.8};             ///< camera position in W [m]
  Eigen::Vector3d target{0.0, 0.2, 0.3};          ///< point looked at, in W [m]
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  ///< direction towards the image top, in W
  double fov_y = 0.6981317007977318;              ///< vertical field of view [rad] (40 deg)
  double near = 0.01;                             ///< near clipping distance [m], > 0
  double far = 20.0;                              ///< far clipping distance [m], > near

  /// Pose of the camera frame C in W (OpenGL axes, see the file comment).
  /// Throws std::invalid_argument when eye == target or up is parallel to the
  /// line of sight.
  Eigen::Isometry3d X_WC() const;
  /// View matrix: X_CW as a 4x4 matrix, mapping W points into C.
  Eigen::Matrix4d view_matrix() const;
  /// OpenGL projection matrix (clip space, depth in [-1, 1]) for an image of
  /// width / height = `aspect`. Throws std::invalid_argument for bad fov_y,
  /// near, far or aspect.
  Eigen::Matrix4d projection_matrix(double aspect) const;
  /// Pixel coordinates (x right, y down, origin top-left) of the W point p_WQ
  /// [m] in an image of width x height pixels, or nothing when the point is
  /// behind the eye or nearer than `near`. Points outside the image give
  /// coordinates outside [0, width) x [0, height).
  std::optional<Eigen::Vector2d> project_to_pixel(const Eigen::Vector3d& p_WQ, int width,
                                                  int height) const;
};

/// Named viewpoints. The robot stands at the origin of W facing +Y (its
/// workspace is in front of it, at y > 0), Z up:
enum class CameraView {
  kFront,  ///< from +Y looking towards -Y: the robot faces the viewer, +X to the left
  kSide,   ///< from +X looking towards -X: the robot's right side, +Y to the right
  kTop,    ///< from +Z looking down: +X to the right, +Y up in the image
  kIso,    ///< from above the front-right (+X, +Y, +Z octant), looking at the centre
};

/// Parses "front", "side", "top" or "iso" (exactly, lower case). Throws
/// vdt::InputError (field "camera") naming the text and the valid names.
CameraView parse_camera_view(std::string_view name);

/// A camera looking from `view` at the centre of `box_W` [m], placed as close
/// as possible while all 8 corners of the box lie inside the central
/// `fill` fraction (0, 1] of an image of width / height = `aspect`. near and
/// far enclose the box with room for a table around it. Throws
/// std::invalid_argument for an empty box, aspect <= 0 or fill outside (0, 1].
Camera camera_preset(CameraView view, const Eigen::AlignedBox3d& box_W, double aspect,
                     double fill = 0.9);

/// Parses "x,y,z,tx,ty,tz": the eye and the target in W, in MILLIMETRES, six
/// comma-separated numbers, spaces allowed around them. The result has the
/// default fov_y and up +Z (+Y when the line of sight is vertical), and
/// near/far scaled to the eye-target distance. Throws vdt::InputError (field
/// "camera") quoting the text and saying what is wrong: wrong count of
/// numbers, a bad or non-finite number, or eye == target.
Camera parse_camera_mm(std::string_view text);

/// Either form: a view name as in parse_camera_view, framed on `box_W` as in
/// camera_preset, or six numbers as in parse_camera_mm. Throws vdt::InputError.
Camera parse_camera(std::string_view text, const Eigen::AlignedBox3d& box_W, double aspect);

}  // namespace vdt::render
