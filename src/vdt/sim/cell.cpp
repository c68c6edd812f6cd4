#include "vdt/sim/cell.hpp"

namespace vdt {

EventsByWaypoint index_events(const Program& program) {
  EventsByWaypoint events;
  for (const GripperEvent& e : program.events)
    events.emplace(e.waypoint, &e);
  return events;
}

AlignedBox3d Cell::hand_box() const {
  const RobotModel& r = *robot_;
  if (!r.components[r.hand_index].geometry.empty())
    return world.aabb(r.hand_index);
  AlignedBox3d box = world.aabb(r.finger_index[0]);
  box.extend(world.aabb(r.finger_index[1]));
  int k = r.components[r.hand_index].parent;
  while (k >= 0 && r.components[k].geometry.empty())
    k = r.components[k].parent;
  if (k >= 0)
    box.extend(world.aabb(k));
  return box;
}

Cell::Cell(const RobotModel& robot, const Scene& scene)
    : world(robot, scene.objects), rules(robot, world), robot_(&robot), scene_(&scene) {
  frames.resize(robot);
  gripper.travel = {0.5 * robot.max_opening, 0.5 * robot.max_opening};
  pose(scene.initial_joints);
}

void Cell::pose(const Joints& joints) {
  q = joints;
  pose_robot(*robot_, world, q, gripper, frames);
}

void Cell::copy_state_from(const Cell& other) {
  world.copy_poses_from(other.world);
  gripper = other.gripper;
  frames = other.frames;
  q = other.q;
}

int Cell::close(const GripperOptions& options) {
  return close_gripper(*robot_, *scene_, world, q, gripper, options, frames);
}

Release Cell::open(const GripperOptions& options) {
  return open_gripper(*robot_, *scene_, world, q, gripper, options, frames);
}

}  // namespace vdt
