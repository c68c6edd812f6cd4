#pragma once
/// The immutable description of the robot: the RV-M1 as a hierarchy of its
/// nine components (paper section 2.1, Fig. 3), each with its transform to its
/// parent, its joint and its geometry, plus the arm dimensions that the
/// closed-form kinematics use. Loaded from a robot description file
/// (data/robots/rv-m1.json, format "vdt-robot" version 2; version 1, whose J1
/// turned the other way, is read by reversing J1's axis).

#include <array>
#include <string>
#include <vector>

#include "vdt/core/pose.hpp"

namespace vdt {

/// Version of the "vdt-robot" format: 2 since J1 turns as on the drive unit
/// (positive clockwise seen from above).
inline constexpr int kRobotFormatVersion = 2;

/// Number of arm joints (J1..J5).
inline constexpr int kNumJoints = 5;

/// Joint angles J1..J5 [rad].
using Joints = std::array<double, kNumJoints>;

/// A simple shape attached to a component or an object.
struct Geometry {
  enum class Shape { Box, Cylinder };
  Shape shape = Shape::Box;
  Vector3d size = Vector3d::Zero();          ///< box: full extents along x, y, z [m]
  double radius = 0;                         ///< cylinder radius [m]
  double length = 0;                         ///< cylinder length along its local z [m]
  Isometry3d X_LG = Isometry3d::Identity();  ///< pose of the shape in its component frame

  /// Half extents of the shape's own bounding box, in the shape frame G [m].
  Vector3d half_extents() const;
};

/// How a component moves relative to its parent.
enum class JointType {
  Fixed,     ///< rigidly attached
  Revolute,  ///< turns by one of J1..J5 about `axis`
  Finger,    ///< slides by half the gripper opening along `axis`
};

/// One component of the hierarchy.
struct Component {
  std::string name;
  int parent = -1;                            ///< index of the parent component; -1 = world
  Isometry3d X_PL0 = Isometry3d::Identity();  ///< pose in the parent at joint value 0
  JointType joint = JointType::Fixed;
  int joint_index = -1;               ///< 0..4 for J1..J5 when Revolute
  Vector3d axis = Vector3d::UnitZ();  ///< joint axis in the component frame (unit)
  std::vector<Geometry> geometry;     ///< collision and visual shapes
  Vector3d color{0.7, 0.7, 0.7};      ///< RGB in [0, 1]
};

/// Dimensions of the arm used by the closed-form kinematics [m]; derived from
/// the component origins when the description is loaded.
struct ArmDimensions {
  double shoulder_height = 0;  ///< J2 axis above the base mounting surface
  double upper_arm = 0;        ///< L1: J2 axis to J3 axis
  double forearm = 0;          ///< L2: J3 axis to J4 (wrist pitch) axis
  double wrist_to_flange = 0;  ///< J4 axis to the hand mounting flange
  double tool_length = 0;      ///< flange to the tool centre point T

  /// The paper's L3: wrist pitch axis to the fingertip centre.
  double wrist_to_tcp() const { return wrist_to_flange + tool_length; }
};

/// Immutable robot description. Build it with load_robot_model().
struct RobotModel {
  std::string name;          ///< e.g. "rv-m1"
  std::string source_path;   ///< the file it was loaded from
  std::string content_hash;  ///< hash of the file's bytes (vdt::content_hash)
  std::vector<Component> components;
  ArmDimensions dims;
  Joints lower{};  ///< joint lower limits [rad]
  Joints upper{};  ///< joint upper limits [rad]
  std::array<std::string, kNumJoints> joint_names;
  double max_opening = 0;  ///< largest gripper opening [m]
  int hand_index = -1;     ///< the component carrying J5 (the hand, frame F)
  std::array<int, 2> finger_index{-1, -1};

  /// Index of the component called `name`, or -1.
  int find(const std::string& name) const;
  /// Pose of T in the hand frame F.
  Isometry3d X_FT() const;
  /// Whether q lies inside all joint ranges (with `slack` [rad] allowed).
  bool within_limits(const Joints& q, double slack = 0) const;
};

/// Loads a robot description given on the command line, by name ("rv-m1",
/// looked up in the data directory) or by path; read with a bound of
/// kMaxRobotFileBytes. `tool_length` [m] overrides the file's tool length
/// when positive (components listed in "moves_with_tool" move with it).
/// Throws InputError naming the file, field and value at fault.
RobotModel load_robot_model(const std::string& name_or_path, double tool_length = -1);

/// Largest robot description file read [bytes] (rv-m1.json is about 10 KB).
inline constexpr size_t kMaxRobotFileBytes = size_t{1} << 20;

/// Loads the bundled description `name` (bundled_robot_path): for names read
/// from files, which must never be paths. Throws InputError when the name is
/// not a bundled description.
RobotModel load_bundled_robot_model(const std::string& name, double tool_length = -1);

/// Parses a description from text; `where` names it in messages.
RobotModel parse_robot_model(const std::string& text, const std::string& where,
                             double tool_length = -1);

}  // namespace vdt
