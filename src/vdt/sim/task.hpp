#pragma once
/// A task: a taught program, the scene it is checked in and the robot it was
/// taught with, loaded and hash-checked in one place for verification,
/// refinement, pictures and the window's replay.

#include <optional>
#include <string>
#include <vector>

#include "vdt/program/program.hpp"
#include "vdt/robot/robot_model.hpp"
#include "vdt/world/scene.hpp"

namespace vdt {

/// A program with its scene and robot.
struct Task {
  Program program;
  std::optional<Scene> scene;         ///< absent when the program embeds none and none was given
  RobotModel robot;                   ///< the description the program names
  std::vector<std::string> warnings;  ///< e.g. the robot description changed since teaching
};

/// Loads the program at `program_path`, the scene at `scene_path` (or, when
/// empty, the one the program embeds) and the robot the program names, and
/// compares the robot description's content hash with the program's: a
/// mismatch is a warning. Throws InputError naming the file and field.
Task load_task(const std::string& program_path, const std::string& scene_path = "");

/// The scene of a task; throws InputError (field "scene") when it has none.
const Scene& task_scene(const Task& task, const std::string& program_path);

}  // namespace vdt
