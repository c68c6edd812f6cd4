#pragma once
/// The scene file (format "vdt-scene" version 2; version 1 of issue 3 is read
/// with its starting J1 negated, since J1 now turns as on the drive unit):
/// the robot's set-up, the objects on the table (plane z = 0) and the task's goals.

#include <optional>
#include <string>
#include <vector>

#include "vdt/core/json_reader.hpp"
#include "vdt/robot/robot_model.hpp"

namespace vdt {

/// Version of the "vdt-scene" format: 2 since J1 is positive clockwise seen
/// from above (the starting `joints`).
inline constexpr int kSceneFormatVersion = 2;

/// Shapes a scene object can have.
enum class ObjectShape {
  Box,            ///< `size`: full extents along the object's x, y, z
  Cylinder,       ///< `radius`, `length`; axis along the object's z
  BlockWithHole,  ///< `size` and a round hole (`hole_radius`, `hole_depth`) centred in its top face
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
  Isometry3d X_WO = Isometry3d::Identity();  ///< initial pose
  bool movable = true;
  Vector3d color{0.6, 0.6, 0.6};  ///< RGB in [0, 1]
  AuxLinesMode aux_mode = AuxLinesMode::Auto;
  std::vector<Segment> aux_lines;  ///< Explicit mode: segments in O [m]

  /// Height of the object along its z [m].
  double height() const;
  /// Whether the object has a hole.
  bool has_hole() const { return shape == ObjectShape::BlockWithHole; }
};

/// Kinds of goal a scene can state.
enum class GoalType {
  OnTopOf,   ///< `object` rests on `support`, centred within `tolerance`
  Inside,    ///< `object` is in `hole`'s hole, coaxial within `tolerance`, at the bottom
  Touching,  ///< `object` touches every object in `with`, gap within `tolerance`
  At,        ///< `object` is at `position`/`rpy` within `tolerance` (and `tolerance_deg`)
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
};

/// A loaded scene.
struct Scene {
  std::string source;  ///< file name, for messages
  Json json;           ///< the file's JSON as read (embedded in programs)
  std::string robot_model = "rv-m1";
  double tool_length = -1;  ///< [m]; -1 = the robot description's
  Joints initial_joints{};  ///< [rad]
  std::vector<SceneObject> objects;
  std::vector<Goal> goals;

  /// Index of the object called `name`, or -1.
  int find(const std::string& name) const;
};

/// Parses a scene from its JSON; `source` names it in messages. Refuses
/// unknown fields, wrong types, non-finite numbers, negative sizes, duplicate
/// names, goals naming unknown objects and a robot.model that is not a bundled
/// description with file, field and value. (Overlaps
/// at the start are checked by check_scene_overlaps, which needs the robot.)
Scene parse_scene(const Json& json, const std::string& source);

/// Reads and parses a scene file (at most kMaxTextFileBytes).
Scene load_scene(const std::string& path);

/// Loads the bundled robot the scene names, with the scene's tool length;
/// throws InputError naming the scene's robot.joints[k] when a starting joint
/// lies outside the robot's range, and refuses a start where objects overlap
/// (check_scene_start), so every command that loads a scene refuses it.
RobotModel load_scene_robot(const Scene& scene);

}  // namespace vdt
