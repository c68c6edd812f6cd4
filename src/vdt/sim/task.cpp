#include "vdt/sim/task.hpp"

#include "vdt/core/error.hpp"
#include "vdt/core/units.hpp"
#include "vdt/program/program_io.hpp"

namespace vdt {

namespace {

// Slack on a waypoint's opening over the gripper's largest [m]: the file's
// 0.001 mm rounding.
constexpr double kOpeningSlack = 1e-6;

// Refuses a waypoint the task cannot hold: an opening wider than the
// gripper opens, a held part that is not an object of the scene (issue 27:
// "held": "ghost" and "opening": 1e9 verified).
void check_waypoints(const Task& task, const std::string& program_path) {
  const std::vector<Waypoint>& waypoints = task.program.waypoints;
  for (size_t i = 0; i < waypoints.size(); ++i) {
    const Waypoint& w = waypoints[i];
    const std::string field = "waypoints[" + std::to_string(i) + "]";
    if (w.opening > task.robot.max_opening + kOpeningSlack)
      throw InputError({program_path, 0, field + ".opening"},
                       "opening " + std::to_string(m_to_mm(w.opening)) +
                           " mm is wider than the gripper opens (" +
                           std::to_string(m_to_mm(task.robot.max_opening)) + " mm)");
    if (!w.held.empty() && task.scene && task.scene->find(w.held) < 0)
      throw InputError({program_path, 0, field + ".held"},
                       "holds \"" + w.held + "\", which is no object of the scene");
  }
}

}  // namespace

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
  // An earlier file of the same description (one that reads as this same
  // model, RobotModel::equivalent_hashes) is no reason to warn.
  if (!task.program.robot_hash.empty() && !task.robot.same_description(task.program.robot_hash))
    task.warnings.push_back(program_path + " was taught with robot description " +
                            task.program.robot_hash + ", " + task.robot.source_path + " is " +
                            task.robot.content_hash);
  check_waypoints(task, program_path);
  return task;
}

const Scene& task_scene(const Task& task, const std::string& program_path) {
  if (!task.scene)
    throw InputError({program_path, 0, "scene"},
                     "the program embeds no scene and no --scene was given");
  return *task.scene;
}

}  // namespace vdt
