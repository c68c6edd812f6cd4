#pragma once
/// The immutable description of the robot: the RV-M1 as a hierarchy of its
/// nine components (paper section 2.1, Fig. 3), each with its transform to its
/// parent, its joint and its geometry, plus the arm dimensions that the
/// closed-form kinematics use. Loaded from a robot description file
/// (data/robots/rv-m1.json, format "vdt-robot" version 3, which gives the
/// joints' top speeds, the hand's speed and GO's time; versions 1 and 2 are
/// converted on reading, robot_model.cpp).

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "vdt/core/pose.hpp"
#include "vdt/robot/joints.hpp"

namespace vdt {

/// Version of the "vdt-robot" format: 2 since J1 turns as on the drive unit
/// (positive clockwise seen from above); 3 since the file gives each joint's
/// top speed ("max_speed") and the gripper's speed and GO time (versions 1
/// and 2 meant the values robot_model.cpp's converter fills in).
inline constexpr int kRobotFormatVersion = 3;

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
  /// Hashes of earlier files of this description that read as this same
  /// model (the file's "same_model_as"; tests/robot checks each claim).
  std::vector<std::string> equivalent_hashes;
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
  double grip_force = 0;    ///< each jaw's force at the firmest grip (GP level 15) [N]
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
  /// Whether a program recorded with robot description `hash` was taught
  /// with this model: the file's own hash or one of equivalent_hashes.
  bool same_description(const std::string& hash) const;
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

/// The bundled RV-M1 description ("rv-m1", its own tool length), loaded once:
/// the drive unit's clock for a program that names no other arm's speeds.
/// Throws InputError when the bundled file cannot be read.
const RobotModel& bundled_rv_m1_model();

/// Parses a description from text; `where` names it in messages.
RobotModel parse_robot_model(const std::string& text, const std::string& where,
                             double tool_length = -1);

}  // namespace vdt
