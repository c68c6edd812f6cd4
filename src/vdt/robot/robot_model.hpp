#pragma once
/// The immutable description of the robot: the RV-M1 as a hierarchy of its
/// nine components (paper section 2.1, Fig. 3), each with its transform to its
/// parent, its joint and its geometry, plus the arm dimensions that the
/// closed-form kinematics use. Loaded from a robot description file
/// (data/robots/rv-m1.json, format "vdt-robot" version 2; version 1, whose J1
/// turned the other way, is read by reversing J1's axis).

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "vdt/core/pose.hpp"
#include "vdt/robot/joints.hpp"

namespace vdt {

/// Version of the "vdt-robot" format: 2 since J1 turns as on the drive unit
/// (positive clockwise seen from above).
inline constexpr int kRobotFormatVersion = 2;

/// Top joint speeds of the RV-M1's J1..J5 [deg/s] (tompa-lab/FORTRONIQ
/// ar/rv-m1/rvm1_podaci.js VMAX, its reading of the manual;
/// shared/reference/rv-m1.md lists them as unverified).
inline constexpr double kRvM1JointSpeedDegS[kNumJoints] = {120, 72, 109, 100, 163};
/// The RV-M1 hand's opening speed, both fingers together [m/s]: 40 mm/s.
inline constexpr double kRvM1FingerSpeed = 0.040;
/// Time the RV-M1's GO takes [s] (FORTRONIQ's assumption: 0.4 s).
inline constexpr double kRvM1GoTime = 0.4;

/// A shape attached to a component (an object's shapes are world/scene.hpp's).
struct Geometry {
  enum class Shape { Box, Cylinder, Sphere, Mesh };
  Shape shape = Shape::Box;
  Vector3d size = Vector3d::Zero();          ///< box: full extents along x, y, z [m]
  double radius = 0;                         ///< cylinder and sphere radius [m]
  double length = 0;                         ///< cylinder length along its local z [m]
  std::string mesh_path;                     ///< mesh: the file (STL, OBJ or DAE), resolved
  Vector3d mesh_scale = Vector3d::Ones();    ///< mesh: scale along x, y, z
  Isometry3d X_LG = Isometry3d::Identity();  ///< pose of the shape in its component frame

  /// Half extents of the shape's own bounding box, in the shape frame G [m]
  /// (a mesh's are not known here: zero).
  Vector3d half_extents() const;
};

/// How a component moves relative to its parent.
enum class JointType {
  Fixed,     ///< rigidly attached
  Revolute,   ///< turns by its chain joint (J1..JN) about `axis`
  Prismatic,  ///< slides by its chain joint along `axis`
  Finger,     ///< slides by half the gripper opening along `axis`
};

/// One component of the hierarchy.
struct Component {
  std::string name;
  int parent = -1;                            ///< index of the parent component; -1 = world
  Isometry3d X_PL0 = Isometry3d::Identity();  ///< pose in the parent at joint value 0
  JointType joint = JointType::Fixed;
  int joint_index = -1;               ///< 0..N-1 for J1..JN when Revolute or Prismatic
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

/// How the tool's inverse kinematics is solved.
enum class IkKind {
  ClosedFormRvM1,  ///< the RV-M1's closed form and 5-axis projection (robot/kinematics.hpp)
  Numeric,         ///< any chain: damped least squares on full 6-D targets (robot/arm_kinematics.hpp)
};

struct ArmDescription;

/// Immutable robot description. Build it with load_robot_model(): from a
/// "vdt-robot" file (the RV-M1) or from any arm's URDF.
struct RobotModel {
  std::string name;          ///< e.g. "rv-m1", or the URDF's robot name
  std::string source_path;   ///< the file it was loaded from
  std::string content_hash;  ///< hash of the file's bytes (vdt::content_hash)
  std::vector<Component> components;
  ArmDimensions dims;        ///< ClosedFormRvM1 only
  IkKind ik = IkKind::ClosedFormRvM1;
  Joints lower{};  ///< joint lower limits [rad or m], one per chain joint
  Joints upper{};  ///< joint upper limits [rad or m]
  std::vector<std::string> joint_names;  ///< one per chain joint, e.g. "J1"
  std::vector<bool> joint_prismatic;     ///< per chain joint: slides [m] (else turns [rad])
  Joints joint_speed{};    ///< top speed of each chain joint [rad/s or m/s]
  double max_opening = 0;  ///< largest gripper opening [m]
  double finger_speed = 0;  ///< speed of the opening, both fingers together [m/s]
  double go_time = 0;       ///< time a full opening (GO) takes [s]
  int hand_index = -1;     ///< the component carrying the tool (the hand, frame F)
  std::array<int, 2> finger_index{-1, -1};
  Isometry3d X_FT_numeric = Isometry3d::Identity();  ///< Numeric: T in F (the tool link's frame)
  Joints home{};  ///< Numeric: the joints a program starts and ends at (NT's pose on the RV-M1: zero)
  /// Numeric: the URDF description the model was built from (its numeric IK's chain).
  std::shared_ptr<const ArmDescription> arm;

  /// Number of chain joints, N (5 for the RV-M1).
  int dof() const { return static_cast<int>(lower.size()); }
  /// Joints all zero, sized for this robot.
  Joints zero_joints() const { return Joints(dof()); }
  /// Whether this is the RV-M1 with its closed-form kinematics.
  bool closed_form() const { return ik == IkKind::ClosedFormRvM1; }
  /// Index of the component called `name`, or -1.
  int find(const std::string& name) const;
  /// Pose of T in the hand frame F.
  Isometry3d X_FT() const;
  /// Whether q lies inside all joint ranges (with `slack` [rad or m] allowed).
  bool within_limits(const Joints& q, double slack = 0) const;
};

/// Loads a robot description given on the command line, by name ("rv-m1",
/// looked up in the data directory) or by path (a path ending in ".urdf" is
/// any arm's URDF, robot/urdf_reader.hpp, with its side file if present); read with a bound of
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
