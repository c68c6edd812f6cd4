#pragma once
// Hand landmarks for tests, written from the hand model's geometry (the
// finger chains of docs/hand.md, worked out here on their own rather than
// through pose_hand): a hand with given flex values and palm pose as MediaPipe
// Hands (21 world and image landmarks of a pinhole webcam) or WebXR (25 joints)
// would report it, and the browser's landmark messages that carry them.

#include <array>
#include <nlohmann/json.hpp>
#include <string>

#include "vdt/core/pose.hpp"
#include "vdt/hand/hand_model.hpp"
#include "vdt/hand/landmarks.hpp"

namespace vdt::test {

using Flex15 = std::array<double, hand::kFlexJointCount>;

/// The wrist landmark in P: the middle of the palm box's proximal face [m],
/// so that the palm centre (midway to the middle knuckle) is P's origin.
inline Vector3d wrist_in_palm() {
  return {-0.050, 0.0, 0.0};
}

/// A fist: every joint bent to `flex`.
inline Flex15 uniform_flex(double flex) {
  Flex15 f;
  f.fill(flex);
  return f;
}

/// The 21 landmarks in P of a hand of `spec` bent by `flex` (MediaPipe order).
inline hand::LandmarkSet landmarks_in_palm(const Flex15& flex,
                                           const hand::HandModelSpec& spec = {}) {
  hand::LandmarkSet p;
  p[hand::kWristLandmark] = wrist_in_palm();
  for (int f = 0; f < hand::kFingerCount; ++f) {
    const hand::FingerSpec& finger = spec.fingers[f];
    // Joint j turns about the link's y; the next joint is `length` along its x.
    Isometry3d X_PL = make_pose(finger.p_PK, rot_z(finger.yaw) * rot_x(finger.roll));
    p[hand::finger_base_landmark(f)] = X_PL.translation();
    for (int j = 0; j < hand::kJointsPerFinger; ++j) {
      X_PL = X_PL * make_pose(Vector3d::Zero(),
                              rot_y(flex[f * hand::kJointsPerFinger + j] * finger.max_bend[j]));
      X_PL = X_PL * make_pose(Vector3d(finger.length[j], 0, 0));
      p[hand::finger_base_landmark(f) + j + 1] = X_PL.translation();
    }
  }
  return p;
}

/// The landmarks moved to frame S by X_SP.
inline hand::LandmarkSet transformed(const hand::LandmarkSet& p_P, const Isometry3d& X_SP) {
  hand::LandmarkSet p_S;
  for (size_t i = 0; i < p_P.size(); ++i)
    p_S[i] = X_SP * p_P[i];
  return p_S;
}

inline nlohmann::json points_json(const hand::LandmarkSet& p) {
  nlohmann::json a = nlohmann::json::array();
  for (const Vector3d& v : p)
    a.push_back({v.x(), v.y(), v.z()});
  return a;
}

/// A webcam that sees the hand: pinhole, focal length in image widths,
/// principal point at the image centre, 640 x 480 px.
struct FakeWebcam {
  double focal = 0.9;  ///< image widths per unit of x / z (about a 58 deg field of view)
  double width = 640, height = 480;
};

/// The "landmarks" message MediaPipe's page would send for a right hand at
/// X_CP in the camera frame (x right, y down, z away from the camera).
inline std::string mediapipe_message(double t, const Isometry3d& X_CP, const Flex15& flex,
                                     const FakeWebcam& camera = {}, const std::string& keys = "",
                                     bool left = false) {
  hand::LandmarkSet p_P = landmarks_in_palm(flex);
  if (left)  // a left hand is the right one mirrored across the palm's x-z plane
    for (Vector3d& v : p_P)
      v.y() = -v.y();
  const hand::LandmarkSet p_C = transformed(p_P, X_CP);
  // World landmarks: camera axes, origin at the hand's centre.
  Vector3d centre = Vector3d::Zero();
  for (const Vector3d& v : p_C)
    centre += v / hand::kLandmarkCount;
  hand::LandmarkSet world, image;
  const double z_wrist = p_C[hand::kWristLandmark].z();
  for (int i = 0; i < hand::kLandmarkCount; ++i) {
    world[i] = p_C[i] - centre;
    const Vector3d& v = p_C[i];
    image[i] = {0.5 + camera.focal * v.x() / v.z(),
                0.5 + camera.focal * v.y() / v.z() * camera.width / camera.height,
                camera.focal * (v.z() - z_wrist) / z_wrist};
  }
  nlohmann::json m = {{"type", "landmarks"},
                      {"t", t},
                      {"source", "mediapipe"},
                      {"handedness", left ? "left" : "right"},
                      {"joints", points_json(world)},
                      {"image", points_json(image)},
                      {"image_size", {camera.width, camera.height}}};
  if (!keys.empty())
    m["keys"] = {keys};
  return m.dump();
}

/// WebXR's 25 joints of a right hand at X_SP: the 21 landmarks plus the
/// metacarpal bases of index..little, a fifth of the way from the wrist to
/// each knuckle.
inline std::string webxr_message(double t, const Isometry3d& X_SP, const Flex15& flex,
                                 const std::string& keys = "") {
  const hand::LandmarkSet p_S = transformed(landmarks_in_palm(flex), X_SP);
  nlohmann::json joints = nlohmann::json::array(), orientations = nlohmann::json::array();
  const Quaterniond q(X_SP.linear());
  auto push = [&](const Vector3d& v) {
    joints.push_back({v.x(), v.y(), v.z()});
    orientations.push_back({q.w(), q.x(), q.y(), q.z()});
  };
  for (int i = 0; i <= 4; ++i)
    push(p_S[i]);
  for (int f = 1; f < hand::kFingerCount; ++f) {
    const int base = hand::finger_base_landmark(f);
    push(p_S[0] + 0.2 * (p_S[base] - p_S[0]));
    for (int j = 0; j < 4; ++j)
      push(p_S[base + j]);
  }
  nlohmann::json m = {{"type", "landmarks"},   {"t", t},           {"source", "webxr"},
                      {"handedness", "right"}, {"joints", joints}, {"orientations", orientations}};
  if (!keys.empty())
    m["keys"] = {keys};
  return m.dump();
}

/// A right hand held up to the webcam `depth` in front of it, palm towards
/// it, fingers up (P's x is the camera's -y, z its +z: the back faces away).
inline Isometry3d palm_facing_camera(double depth) {
  Matrix3d R_CP;
  R_CP.col(0) = -Vector3d::UnitY();
  R_CP.col(2) = Vector3d::UnitZ();
  R_CP.col(1) = R_CP.col(2).cross(R_CP.col(0));
  return make_pose(Vector3d(0, 0, depth), R_CP);
}

}  // namespace vdt::test
