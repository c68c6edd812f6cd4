#pragma once
/// The operator's hand as 19 boxes (docs/hand.md lists them): forearm stub,
/// wrist, palm and thumb base are rigid with the palm frame P; each finger
/// has three links bent by the glove's flex values. An immutable HandModel
/// holds the sizes; pose_hand() places the parts in the world without
/// allocating.

#include <Eigen/Geometry>
#include <array>
#include <span>

#include "vdt/core/pose.hpp"
#include "vdt/hand/trace.hpp"

namespace vdt::hand {

/// Number of parts of the hand model.
inline constexpr int kHandPartCount = 19;
/// Parts rigid with the palm frame, in part order: forearm, wrist, palm, thumb base.
inline constexpr int kRigidPartCount = 4;
/// Indices of the rigid parts.
inline constexpr int kForearmPart = 0;
inline constexpr int kWristPart = 1;
inline constexpr int kPalmPart = 2;
inline constexpr int kThumbBasePart = 3;

/// Index of link `link` (0..2, from the palm outwards) of finger `finger`
/// (0 thumb .. 4 little). For the thumb the links are metacarpal, proximal and
/// distal phalanx; for the others proximal, middle and distal phalanx.
constexpr int finger_part(int finger, int link) {
  return kRigidPartCount + finger * kJointsPerFinger + link;
}

/// Short name of part `part` (0..18), e.g. "palm", "index_middle".
const char* part_name(int part);

/// A part rigid with the palm: an axis-aligned box in P.
struct RigidPartSpec {
  Vector3d p_PG;          ///< box centre in P [m]
  Vector3d half_extents;  ///< box half sizes along P's axes [m], > 0
};

/// One finger: a chain of three links. The base frame K sits at the first
/// joint, R_PK = Rz(yaw) * Rx(roll); joint j turns link j about its own +y by
/// flex * max_bend[j], which bends a finger of roll 0 towards -z (into the
/// palm). Link j's frame is at its joint, x along the link.
struct FingerSpec {
  Vector3d p_PK;                      ///< first joint in P [m]
  double yaw = 0.0;                   ///< splay about P's z [rad]; 0 points along +x
  double roll = 0.0;                  ///< twist about the finger's x [rad]
  std::array<double, 3> length{};     ///< link lengths, joint to joint [m], > 0
  std::array<double, 3> width{};      ///< box size along the link's y [m], > 0
  std::array<double, 3> thickness{};  ///< box size along the link's z [m], > 0
  std::array<double, 3> max_bend{};   ///< joint angle at flex 1 [rad], in [0, pi]
};

/// All sizes of a hand. The default is an adult right hand (docs/hand.md).
struct HandModelSpec {
  std::array<RigidPartSpec, kRigidPartCount> rigid;  ///< forearm, wrist, palm, thumb base
  std::array<FingerSpec, kFingerCount> fingers;      ///< thumb, index, middle, ring, little

  /// The default adult right hand.
  HandModelSpec();
};

/// Immutable sizes and joint offsets of the hand.
class HandModel {
 public:
  /// Throws std::invalid_argument (naming part and value) for a non-positive
  /// size, a non-finite number or a max_bend outside [0, pi].
  explicit HandModel(const HandModelSpec& spec = HandModelSpec());

  const HandModelSpec& spec() const { return spec_; }

 private:
  HandModelSpec spec_;
};

/// The hand placed in the world: part i is a box centred at X_WG[i] with
/// half sizes half_extents[i] along the axes of G.
struct HandPose {
  std::array<Isometry3d, kHandPartCount> X_WG;        ///< box frames in world [m]
  std::array<Vector3d, kHandPartCount> half_extents;  ///< box half sizes [m]
};

/// Poses the hand from the palm pose X_WP and 5 (per finger: its joints bend
/// together) or 15 (per joint) flex values in [0, 1] (values outside are
/// clamped). Throws std::invalid_argument for another count.
HandPose pose_hand(const HandModel& model, const Isometry3d& X_WP, std::span<const double> flex);
/// Poses the hand from a sample's X_WP and flex (a sample without flex: flat hand).
HandPose pose_hand(const HandModel& model, const HandSample& sample);

/// World position [m] of the tip of finger `finger` (0 thumb .. 4 little):
/// the centre of the distal link's outer face.
Vector3d fingertip_position(const HandPose& pose, int finger);

/// World-axis-aligned bounding box [m] of part `part`.
Eigen::AlignedBox3d part_box_world(const HandPose& pose, int part);
/// World-axis-aligned bounding box [m] of the palm (for touching the robot's hand).
Eigen::AlignedBox3d palm_box_world(const HandPose& pose);
/// World-axis-aligned bounding box [m] of all 19 parts.
Eigen::AlignedBox3d hand_box_world(const HandPose& pose);

}  // namespace vdt::hand
