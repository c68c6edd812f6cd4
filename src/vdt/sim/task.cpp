#include "vdt/sim/task.hpp"

#include "vdt/core/error.hpp"
#include "vdt/program/program_io.hpp"

namespace vdt {

Task load_task(const std::string& program_path, const std::string& scene_path) {
  Task task{load_program(program_path), std::nullopt, {}, {}};
  try {
    task.robot = load_program_robot(task.program);
  } catch (const InputError& e) {
    if (!e.where().file.empty())
      throw;
    throw InputError({program_path, e.where().line, e.where().field}, e.reason());
  }
  if (!scene_path.empty())
    task.scene = load_scene(scene_path);
  else if (task.program.scene.is_object())
    task.scene = parse_scene(task.program.scene, program_path + " (embedded scene)");
  if (!task.program.robot_hash.empty() && task.program.robot_hash != task.robot.content_hash)
    task.warnings.push_back(program_path + " was taught with robot description " +
                            task.program.robot_hash + ", " + task.robot.source_path + " is " +
                            task.robot.content_hash);
  return task;
}

const Scene& task_scene(const Task& task, const std::string& program_path) {
  if (!task.scene)
    throw InputError({program_path, 0, "scene"},
                     "the program embeds no scene and no --scene was given");
  return *task.scene;
}

}  // namespace vdt
