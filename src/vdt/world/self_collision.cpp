#include "vdt/world/self_collision.hpp"

#include <cassert>

#include "vdt/robot/arm.hpp"
#include "vdt/robot/kinematics.hpp"
#include "vdt/world/collision.hpp"

namespace vdt {

namespace {

// The rigid group of each component: the component its chain of fixed
// joints leads up to (the root of the group moves by a joint or is the root).
std::vector<int> rigid_groups(const RobotModel& robot) {
  std::vector<int> group(robot.components.size());
  for (size_t i = 0; i < robot.components.size(); ++i) {
    int k = static_cast<int>(i);
    while (robot.components[k].joint == JointType::Fixed && robot.components[k].parent >= 0)
      k = robot.components[k].parent;
    group[i] = k;
  }
  return group;
}

// Whether two groups are the same or joined by one movable joint.
bool groups_adjacent(const RobotModel& robot, const std::vector<int>& group, int a, int b) {
  const int ga = group[a], gb = group[b];
  const auto parent_group = [&](int g) {
    const int p = robot.components[g].parent;
    return p >= 0 ? group[p] : -1;
  };
  return ga == gb || parent_group(ga) == gb || parent_group(gb) == ga;
}

// Whether the description allows the links named as the two components.
bool description_allows(const ArmDescription& arm, const Component& a, const Component& b) {
  const int la = arm.find_link(a.name);
  const int lb = arm.find_link(b.name);
  return la >= 0 && lb >= 0 && arm.contact_allowed(la, lb);
}

// The pairs not left out by the description alone (every rule but "Default").
std::vector<SelfCollisionPair> candidate_pairs(const RobotModel& robot) {
  std::vector<SelfCollisionPair> pairs;
  const std::vector<int> group = rigid_groups(robot);
  const auto is_finger = [&](int c) {
    return c == robot.finger_index[0] || c == robot.finger_index[1];
  };
  const auto on_tool = [&](int c) {
    return robot.hand_index >= 0 && group[c] == group[robot.hand_index];
  };
  const int n = static_cast<int>(robot.components.size());
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < a; ++b) {
      const Component& ca = robot.components[a];
      const Component& cb = robot.components[b];
      if (ca.geometry.empty() || cb.geometry.empty() || groups_adjacent(robot, group, a, b))
        continue;
      // The gripper's fingers close against each other and slide on the tool.
      if ((is_finger(a) || is_finger(b)) && (is_finger(a) || on_tool(a)) &&
          (is_finger(b) || on_tool(b)))
        continue;
      if (description_allows(*robot.arm, ca, cb))
        continue;
      pairs.push_back({a, b});
    }
  }
  return pairs;
}

}  // namespace

std::vector<SelfCollisionPair> self_collision_pairs(const RobotModel& robot,
                                                    const CollisionWorld& world) {
  if (!robot.arm)
    return {};
  assert(world.num_robot_bodies() == static_cast<int>(robot.components.size()));
  std::vector<SelfCollisionPair> pairs = candidate_pairs(robot);
  // "Default": what overlaps at home, fingers open, is how the arm is drawn.
  CollisionWorld home = world;
  RobotFrames frames;
  frames.resize(robot);
  forward_kinematics(robot, robot.home, robot.max_opening, frames);
  home.set_robot(frames);
  // Touching counts too, so that first_collision never stops at home.
  std::erase_if(pairs,
                [&](const SelfCollisionPair& p) { return home.collide(p.distal, p.proximal); });
  return pairs;
}

}  // namespace vdt
