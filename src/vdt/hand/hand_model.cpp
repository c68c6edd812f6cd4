#include "vdt/hand/hand_model.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "vdt/core/units.hpp"

namespace vdt::hand {

namespace {

constexpr const char* kPartNames[kHandPartCount] = {
    "forearm",         "wrist",           "palm",           "thumb_base",    "thumb_metacarpal",
    "thumb_proximal",  "thumb_distal",    "index_proximal", "index_middle",  "index_distal",
    "middle_proximal", "middle_middle",   "middle_distal",  "ring_proximal", "ring_middle",
    "ring_distal",     "little_proximal", "little_middle",  "little_distal"};

constexpr const char* kFingerNames[kFingerCount] = {"thumb", "index", "middle", "ring", "little"};

FingerSpec finger(const Vector3d& p_PK, double yaw_deg, double roll_deg,
                  const std::array<double, 3>& length, const std::array<double, 3>& width,
                  const std::array<double, 3>& thickness,
                  const std::array<double, 3>& max_bend_deg) {
  FingerSpec f;
  f.p_PK = p_PK;
  f.yaw = deg_to_rad(yaw_deg);
  f.roll = deg_to_rad(roll_deg);
  f.length = length;
  f.width = width;
  f.thickness = thickness;
  for (size_t j = 0; j < 3; ++j)
    f.max_bend[j] = deg_to_rad(max_bend_deg[j]);
  return f;
}

[[noreturn]] void bad_size(const std::string& what, double value) {
  std::ostringstream ss;
  ss << "HandModel: " << what << " = " << value;
  throw std::invalid_argument(ss.str());
}

void check_positive(const std::string& what, double value) {
  if (!(std::isfinite(value) && value > 0.0))
    bad_size(what + " must be > 0 [m], got", value);
}

void check_finite(const std::string& what, double value) {
  if (!std::isfinite(value))
    bad_size(what + " must be finite, got", value);
}

// Box of half sizes `h` at X_WG: its world AABB has half sizes |R_WG| h.
Eigen::AlignedBox3d box_world(const Isometry3d& X_WG, const Vector3d& h) {
  const Vector3d c = X_WG.translation();
  const Vector3d e = X_WG.linear().cwiseAbs() * h;
  return Eigen::AlignedBox3d(c - e, c + e);
}

}  // namespace

const char* part_name(int part) {
  assert(part >= 0 && part < kHandPartCount);
  return kPartNames[part];
}

// An adult right hand of about 19 cm from wrist crease to middle fingertip;
// sizes in metres, angles in degrees here for reading (converted in finger()).
HandModelSpec::HandModelSpec() {
  // Rigid parts: forearm stub and wrist behind the palm, the thumb's fleshy base
  // (thenar) on the thumb side, below the palm's mid-plane.
  rigid[kForearmPart] = {{-0.125, 0.0, 0.0}, {0.050, 0.030, 0.022}};
  rigid[kWristPart] = {{-0.0625, 0.0, 0.0}, {0.0125, 0.030, 0.018}};
  rigid[kPalmPart] = {{0.0, 0.0, 0.0}, {0.050, 0.043, 0.015}};
  rigid[kThumbBasePart] = {{-0.020, 0.038, -0.008}, {0.025, 0.012, 0.012}};

  // Thumb: from the CMC joint near the wrist, splayed 40 deg towards +y and
  // rolled -45 deg so that it bends across the palm (towards -z and -y).
  fingers[0] = finger({-0.030, 0.040, -0.008}, 40.0, -45.0, {0.045, 0.032, 0.025},
                      {0.022, 0.020, 0.018}, {0.020, 0.018, 0.016}, {45.0, 60.0, 80.0});
  // Fingers: parallel along +x from the knuckles at the palm's front edge.
  const std::array<double, 3> finger_bend = {90.0, 100.0, 80.0};
  fingers[1] = finger({0.050, 0.021, 0.0}, 0.0, 0.0, {0.040, 0.024, 0.018}, {0.019, 0.017, 0.015},
                      {0.018, 0.016, 0.014}, finger_bend);
  fingers[2] = finger({0.050, 0.0, 0.0}, 0.0, 0.0, {0.045, 0.028, 0.019}, {0.019, 0.017, 0.015},
                      {0.018, 0.016, 0.014}, finger_bend);
  fingers[3] = finger({0.050, -0.021, 0.0}, 0.0, 0.0, {0.042, 0.027, 0.019}, {0.018, 0.016, 0.014},
                      {0.017, 0.015, 0.013}, finger_bend);
  fingers[4] = finger({0.047, -0.036, 0.0}, 0.0, 0.0, {0.033, 0.019, 0.017}, {0.016, 0.014, 0.013},
                      {0.015, 0.013, 0.012}, finger_bend);
}

HandModel::HandModel(const HandModelSpec& spec) : spec_(spec) {
  // Every size positive and finite, every offset finite, bends within [0, pi].
  for (int i = 0; i < kRigidPartCount; ++i) {
    const auto& r = spec_.rigid[static_cast<size_t>(i)];
    for (int k = 0; k < 3; ++k) {
      check_finite(std::string(kPartNames[i]) + " centre", r.p_PG[k]);
      check_positive(std::string(kPartNames[i]) + " half extent", r.half_extents[k]);
    }
  }
  for (int f = 0; f < kFingerCount; ++f) {
    const auto& s = spec_.fingers[static_cast<size_t>(f)];
    const std::string name = kFingerNames[f];
    for (int k = 0; k < 3; ++k)
      check_finite(name + " base position", s.p_PK[k]);
    check_finite(name + " yaw", s.yaw);
    check_finite(name + " roll", s.roll);
    for (size_t j = 0; j < 3; ++j) {
      const std::string link = name + " link " + std::to_string(j);
      check_positive(link + " length", s.length[j]);
      check_positive(link + " width", s.width[j]);
      check_positive(link + " thickness", s.thickness[j]);
      if (!(s.max_bend[j] >= 0.0 && s.max_bend[j] <= kPi))
        bad_size(link + " max_bend must be in [0, pi] [rad], got", s.max_bend[j]);
    }
  }
}

HandPose pose_hand(const HandModel& model, const Isometry3d& X_WP, std::span<const double> flex) {
  if (flex.size() != static_cast<size_t>(kFingerCount) &&
      flex.size() != static_cast<size_t>(kFlexJointCount))
    throw std::invalid_argument("pose_hand: expected 5 or 15 flex values, got " +
                                std::to_string(flex.size()));
  const HandModelSpec& spec = model.spec();
  HandPose pose;

  // Rigid parts: boxes with P's axes.
  for (int i = 0; i < kRigidPartCount; ++i) {
    const auto& r = spec.rigid[static_cast<size_t>(i)];
    pose.X_WG[static_cast<size_t>(i)] = X_WP * make_pose(r.p_PG);
    pose.half_extents[static_cast<size_t>(i)] = r.half_extents;
  }

  // Fingers: X_WL(j) = X_WL(j-1) * [length(j-1) along x] * Ry(flex * max_bend).
  for (int f = 0; f < kFingerCount; ++f) {
    const FingerSpec& s = spec.fingers[static_cast<size_t>(f)];
    Isometry3d X_WJ = X_WP * make_pose(s.p_PK, rot_z(s.yaw) * rot_x(s.roll));  // joint 0
    for (int j = 0; j < kJointsPerFinger; ++j) {
      const size_t sj = static_cast<size_t>(j);
      const size_t k = flex.size() == static_cast<size_t>(kFlexJointCount)
                           ? static_cast<size_t>(f * kJointsPerFinger + j)
                           : static_cast<size_t>(f);
      const double bend = std::clamp(flex[k], 0.0, 1.0) * s.max_bend[sj];
      const Isometry3d X_WL = X_WJ * make_pose(Vector3d::Zero(), rot_y(bend));
      const size_t part = static_cast<size_t>(finger_part(f, j));
      pose.X_WG[part] = X_WL * make_pose(Vector3d(0.5 * s.length[sj], 0.0, 0.0));
      pose.half_extents[part] =
          Vector3d(0.5 * s.length[sj], 0.5 * s.width[sj], 0.5 * s.thickness[sj]);
      X_WJ = X_WL * make_pose(Vector3d(s.length[sj], 0.0, 0.0));  // next joint
    }
  }
  return pose;
}

HandPose pose_hand(const HandModel& model, const HandSample& sample) {
  static constexpr std::array<double, kFingerCount> kFlat{};
  if (sample.flex_count == kFingerCount || sample.flex_count == kFlexJointCount)
    return pose_hand(
        model, sample.X_WP,
        std::span<const double>(sample.flex.data(), static_cast<size_t>(sample.flex_count)));
  return pose_hand(model, sample.X_WP, kFlat);
}

Vector3d fingertip_position(const HandPose& pose, int finger) {
  assert(finger >= 0 && finger < kFingerCount);
  const size_t part = static_cast<size_t>(finger_part(finger, kJointsPerFinger - 1));
  return pose.X_WG[part] * Vector3d(pose.half_extents[part].x(), 0.0, 0.0);
}

Eigen::AlignedBox3d part_box_world(const HandPose& pose, int part) {
  assert(part >= 0 && part < kHandPartCount);
  const size_t i = static_cast<size_t>(part);
  return box_world(pose.X_WG[i], pose.half_extents[i]);
}

Eigen::AlignedBox3d palm_box_world(const HandPose& pose) {
  return part_box_world(pose, kPalmPart);
}

Eigen::AlignedBox3d hand_box_world(const HandPose& pose) {
  Eigen::AlignedBox3d box;  // empty
  for (int i = 0; i < kHandPartCount; ++i)
    box.extend(part_box_world(pose, i));
  return box;
}

}  // namespace vdt::hand
