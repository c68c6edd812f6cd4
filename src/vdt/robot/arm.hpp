#pragma once
/// The description of any serial arm, read from its URDF (robot/urdf_reader.hpp):
/// links with their collision and visual shapes, joints (revolute, continuous,
/// prismatic, fixed; mimic joints), the movable chain from the root link to
/// the tool link, the gripper's joints, and what URDF lacks (joint speeds, the
/// gripper's stroke, speed and force, the GO time) with documented defaults
/// (docs/robots.md). Immutable once loaded; its kinematics are in
/// robot/arm_kinematics.hpp.

#include <string>
#include <utility>
#include <vector>

#include "vdt/core/pose.hpp"
#include "vdt/robot/joints.hpp"

namespace vdt {

/// One shape of a link, in the link frame L (URDF <collision> or <visual>).
struct LinkShape {
  enum class Kind { Box, Cylinder, Sphere, Mesh };
  Kind kind = Kind::Box;
  Vector3d size = Vector3d::Zero();        ///< box: full extents along x, y, z [m]
  double radius = 0;                       ///< cylinder and sphere radius [m]
  double length = 0;                       ///< cylinder length along its local z [m]
  std::string mesh_path;                   ///< mesh: the file, resolved (package:// expanded)
  Vector3d mesh_scale = Vector3d::Ones();  ///< mesh: scale along x, y, z
  Isometry3d X_LG = Isometry3d::Identity();  ///< pose of the shape in its link frame
  Vector3d rgb{0.7, 0.7, 0.7};             ///< display colour, RGB in [0, 1] (visual shapes)
};

/// One link (rigid body) of the arm.
struct ArmLink {
  std::string name;
  int parent_joint = -1;              ///< the joint whose child this link is; -1 for the root
  std::vector<LinkShape> collision;   ///< what collides (URDF <collision>)
  std::vector<LinkShape> visual;      ///< what is drawn (URDF <visual>)
};

/// How a joint moves its child link.
enum class ArmJointType { Fixed, Revolute, Continuous, Prismatic };

/// One joint, from its parent link to its child link.
struct ArmJoint {
  std::string name;
  ArmJointType type = ArmJointType::Fixed;
  int parent_link = -1;
  int child_link = -1;
  Isometry3d X_PJ = Isometry3d::Identity();  ///< joint frame in the parent link frame (URDF origin)
  Vector3d axis = Vector3d::UnitZ();         ///< unit axis in the joint frame
  double lower = 0;      ///< lower limit [rad or m]; -infinity for continuous joints
  double upper = 0;      ///< upper limit [rad or m]; +infinity for continuous joints
  double max_speed = 0;  ///< speed used to time motions [rad/s or m/s]
  int mimic = -1;               ///< the joint this one follows (URDF <mimic>), or -1
  double mimic_multiplier = 1;  ///< value = multiplier * followed + offset
  double mimic_offset = 0;      ///< [rad or m]

  bool movable() const { return type != ArmJointType::Fixed; }
  bool angular() const { return type == ArmJointType::Revolute || type == ArmJointType::Continuous; }
};

/// The gripper: its own joints from the URDF (fingers), or the default
/// parallel gripper at the tool link for an arm without fingers.
struct ArmGripper {
  std::vector<int> joints;   ///< the finger joints (movable joints off the chain), may be empty
  bool modelled = false;     ///< true when `joints` come from the URDF
  double stroke = 0;         ///< full opening [m]
  double speed = 0;          ///< opening speed of the two fingers together [m/s]
  double force = 0;          ///< gripping force per finger [N]
  double go_time = 0;        ///< time a full opening (GO) takes [s]
};

/// Immutable description of a serial arm.
struct ArmDescription {
  std::string name;          ///< the URDF's robot name
  std::string source_path;   ///< the URDF file
  std::string content_hash;  ///< hash of the URDF's bytes (vdt::content_hash)
  std::vector<ArmLink> links;
  std::vector<ArmJoint> joints;  ///< in tree order: a joint's parent link comes before it
  int root_link = -1;
  int tool_link = -1;
  std::vector<int> chain;        ///< movable non-mimic joints from root to tool, base to tool (Q1..QN)
  ArmGripper gripper;
  /// Link pairs never checked against each other: adjacent links and the
  /// pairs named in the description (as an SRDF's disable_collisions).
  std::vector<std::pair<int, int>> allowed_contacts;

  /// Number of movable joints on the chain, N.
  int dof() const { return static_cast<int>(chain.size()); }
  /// Index of the link called `name`, or -1.
  int find_link(const std::string& name) const;
  /// Index of the joint called `name`, or -1.
  int find_joint(const std::string& name) const;
  /// Whether the pair of links (either order) is never checked for collision.
  bool contact_allowed(int link_a, int link_b) const;
  /// Link pairs to check for self-collision: both with collision shapes, not allowed.
  std::vector<std::pair<int, int>> self_collision_pairs() const;
};

}  // namespace vdt
