#pragma once
/// The scene file (format "vdt-scene" version 2; version 1 of issue 3 is read
/// with its starting J1 negated, since J1 now turns as on the drive unit):
/// the robot's set-up, the objects on the table (plane z = 0) and the task's goals.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "vdt/core/json_reader.hpp"
#include "vdt/robot/robot_model.hpp"

namespace vdt {

/// Version of the "vdt-scene" format: 2 since J1 is positive clockwise seen
/// from above (the starting `joints`). The shapes sphere, compound and mesh,
/// an object's mass, density and friction and the table's friction are
/// optional fields read in either version.
inline constexpr int kSceneFormatVersion = 2;
/// Version 3 adds a robot read from any arm's URDF: "robot": {"urdf": PATH
/// (relative to the scene file), "tool_link": LINK, "joints": [...]}.
inline constexpr int kSceneFormatUrdfVersion = 3;

/// Shapes a scene object can have.
enum class ObjectShape {
  Box,            ///< `size`: full extents along the object's x, y, z
  Cylinder,       ///< `radius`, `length`; axis along the object's z
  BlockWithHole,  ///< `size` and a round hole (`hole_radius`, `hole_depth`) in its top face,
                  ///< its axis `hole_offset` from the face's centre
  Sphere,         ///< `radius`; the frame O at its bottom point
  Compound,       ///< `parts`: boxes, cylinders and spheres posed in O, one rigid body
  Mesh,           ///< `mesh`: a closed triangle mesh read from an STL or OBJ file, in O
};

/// The shape's name in the scene file ("box", "sphere", ...).
const char* to_string(ObjectShape shape);

/// One part of a compound object: a box, a cylinder or a sphere with its own
/// frame P (the centre of its bottom face; a sphere's bottom point) posed in O.
struct ObjectPart {
  ObjectShape shape = ObjectShape::Box;      ///< Box, Cylinder or Sphere
  Vector3d size = Vector3d::Zero();          ///< box: full extents [m]
  double radius = 0;                         ///< cylinder and sphere [m]
  double length = 0;                         ///< cylinder [m]
  Isometry3d X_OP = Isometry3d::Identity();  ///< the part's frame in O [m]

  /// Volume of the part [m^3].
  double volume() const;
  /// Bounding box of the part in O [m].
  Eigen::AlignedBox3d bounds_O() const;
};

/// A closed, consistently oriented triangle mesh in the object frame O [m]
/// (every edge shared by exactly two triangles, in opposite directions).
struct TriangleMesh {
  std::vector<Vector3d> vertices_O;         ///< vertex positions p_OV [m]
  std::vector<Eigen::Vector3i> triangles;  ///< vertex indices, counter-clockwise seen from outside
  double volume = 0;                        ///< enclosed volume [m^3], > 0
};

/// How an object's auxiliary lines (paper section 3.5) are chosen.
enum class AuxLinesMode { Auto, None, Explicit };

/// A segment in the object frame [m].
struct Segment {
  Vector3d a = Vector3d::Zero();
  Vector3d b = Vector3d::Zero();
};

/// One object. Its frame O sits at the centre of its bottom face.
struct SceneObject {
  std::string name;
  ObjectShape shape = ObjectShape::Box;
  Vector3d size = Vector3d::Zero();          ///< box and block: full extents [m]
  double radius = 0;                         ///< cylinder [m]
  double length = 0;                         ///< cylinder [m]
  double hole_radius = 0;                    ///< block_with_hole [m]
  double hole_depth = 0;                     ///< block_with_hole [m]
  /// block_with_hole: the hole's axis from the block's centre, along O's x and y [m].
  Eigen::Vector2d hole_offset = Eigen::Vector2d::Zero();
  Isometry3d X_WO = Isometry3d::Identity();  ///< initial pose
  bool movable = true;
  Vector3d color{0.6, 0.6, 0.6};  ///< RGB in [0, 1]
  AuxLinesMode aux_mode = AuxLinesMode::Auto;
  std::vector<Segment> aux_lines;  ///< Explicit mode: segments in O [m]
  std::vector<ObjectPart> parts;   ///< compound: its parts, at least one
  std::string mesh_file;           ///< mesh: the file as the scene names it
  std::string mesh_path;           ///< mesh: the file found (relative to the scene file)
  double mesh_scale = 1;           ///< mesh: factor applied to the file's coordinates [mm]
  std::shared_ptr<const TriangleMesh> mesh;  ///< mesh: its triangles in O (shared by copies)
  double density = 700;   ///< [kg/m^3]; "density", default 700 (wood)
  double mass = 0;        ///< [kg]: "mass" [g] when given, else density × volume()
  bool mass_given = false;  ///< whether the scene gave "mass" (else it came from density)
  double friction = 0.5;  ///< Coulomb friction coefficient, "friction", default 0.5

  /// Height of the object's top above its frame O, along its z [m].
  double height() const;
  /// Bounding box of the object's body in O [m].
  Eigen::AlignedBox3d bounds_O() const;
  /// Volume of the body [m^3] (a compound's parts summed; overlaps counted twice).
  double volume() const;
  /// Whether the object has a hole.
  bool has_hole() const { return shape == ObjectShape::BlockWithHole; }
  /// A hole's mouth: the centre of the hole's circle in the top face, in O [m].
  Vector3d hole_mouth_O() const { return {hole_offset.x(), hole_offset.y(), size.z()}; }
  /// A hole's floor: the centre of its bottom, in O [m].
  Vector3d hole_floor_O() const {
    return {hole_offset.x(), hole_offset.y(), size.z() - hole_depth};
  }
  /// The turn about O's z that maps the body onto itself [rad]: pi/2 for a
  /// box (or a block with a centred hole) with a square footprint, pi for
  /// any other box, 0 for a body the same at every turn (an upright
  /// cylinder, a sphere), 2 pi (no symmetry assumed) for the rest.
  double yaw_symmetry() const;
};

/// Kinds of goal a scene can state.
enum class GoalType {
  OnTopOf,   ///< `object` rests on `support`, centred within `tolerance`
  Inside,    ///< `object` is in `hole`'s hole, coaxial within `tolerance`, at the bottom
  Touching,  ///< `object` touches every object in `with`, gap within `tolerance`
  At,  ///< `object` is at `position`/`rpy` (or `yaw`) within `tolerance` (and `tolerance_deg`)
};

struct Goal {
  GoalType type = GoalType::OnTopOf;
  std::string object;
  std::string support;                       ///< OnTopOf
  std::string hole;                          ///< Inside: the object with the hole
  std::vector<std::string> with;             ///< Touching
  Isometry3d X_WO = Isometry3d::Identity();  ///< At
  double tolerance = 0.002;                  ///< [m]
  double tolerance_angle = 0.0175;           ///< At [rad]
  /// At given by `yaw` (not `rpy`): only the turn about the vertical is
  /// judged, modulo the object's yaw_symmetry(), within tolerance_angle
  /// (default 5 deg then).
  bool yaw_only = false;
};

/// A loaded scene.
struct Scene {
  std::string source;  ///< file name, for messages
  Json json;           ///< the file's JSON as read, mesh files by their absolute path (embedded in programs)
  std::string robot_model = "rv-m1";  ///< the bundled description, or the URDF's robot name
  std::string robot_urdf;       ///< a URDF robot: its file (absolute); empty for a bundled one
  std::string robot_tool_link;  ///< a URDF robot: its tool link; empty for the default rule
  double tool_length = -1;  ///< [m]; -1 = the robot description's
  Joints initial_joints{};  ///< [rad, or m for a prismatic joint], one per chain joint
  std::vector<SceneObject> objects;
  std::vector<Goal> goals;
  double table_friction = 0.5;  ///< Coulomb friction of the table top, "table.friction"

  /// Index of the object called `name`, or -1.
  int find(const std::string& name) const;
};

/// Parses a scene from its JSON; `source` names it in messages, and a mesh
/// object's `file` is found relative to the directory of `source` (for an
/// embedded scene "DIR/prog.json (embedded scene)", DIR). Refuses
/// unknown fields, wrong types, non-finite numbers, negative sizes, duplicate
/// names, goals naming unknown objects and a robot.model that is not a bundled
/// description with file, field and value. (Overlaps
/// at the start are checked by check_scene_overlaps, which needs the robot.)
Scene parse_scene(const Json& json, const std::string& source);

/// Reads and parses a scene file (at most kMaxTextFileBytes).
Scene load_scene(const std::string& path);

/// Loads the robot the scene names (bundled, or its URDF), with the scene's tool length;
/// refuses (check_scene_start) a starting joint outside the robot's range
/// (robot.joints[k]), an arm penetrating itself at its start joints
/// (robot.joints, naming the two links) and objects that overlap at the start,
/// so every command that loads a scene refuses them.
RobotModel load_scene_robot(const Scene& scene);

}  // namespace vdt
