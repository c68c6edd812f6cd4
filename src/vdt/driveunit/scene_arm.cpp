#include "vdt/driveunit/scene_arm.hpp"

#include <algorithm>
#include <cmath>

namespace vdt {

SceneArm::SceneArm(const RobotModel& robot, const Scene& scene, const SceneArmOptions& options,
                   std::function<void(const Joints&, double)> on_step)
    : robot_(robot), options_(options), on_step_(std::move(on_step)), q_(scene.initial_joints) {
  world_ = std::make_unique<CollisionWorld>(robot_, scene.objects);
  for (size_t i = 0; i < scene.objects.size(); ++i)
    world_->set_pose(world_->object_body(static_cast<int>(i)), scene.objects[i].X_WO);
  rules_ = std::make_unique<RobotCollisionRules>(robot_, *world_);
  frames_.resize(robot_);
}

SceneArm::~SceneArm() = default;

std::string SceneArm::collision_at(const Joints& q) {
  // Fingers open: grasping is not modelled here (see the header).
  forward_kinematics(robot_, q, robot_.max_opening, frames_);
  world_->set_robot(frames_);
  for (const auto& [pair, depth] : rules_->all_collisions(*world_, -1))
    if (depth > options_.penetration_tolerance)
      return world_->name(pair.a) + " collides with " +
             (pair.b == kTable ? std::string("the table") : world_->name(pair.b)) + " (" +
             unit_number(m_to_mm(depth)) + " mm deep)";
  return "";
}

std::string SceneArm::step_to(const Joints& a, const Joints& b, double t0, double duration) {
  // Joint interpolation in steps of at most max_joint_step.
  double largest = 0;
  for (int j = 0; j < kNumJoints; ++j)
    largest = std::max(largest, std::abs(b[j] - a[j]));
  const int steps = std::max(1, static_cast<int>(std::ceil(largest / options_.max_joint_step)));
  for (int k = 1; k <= steps; ++k) {
    const double s = static_cast<double>(k) / steps;
    Joints q;
    for (int j = 0; j < kNumJoints; ++j)
      q[j] = a[j] + s * (b[j] - a[j]);
    if (std::string why = collision_at(q); !why.empty())
      return why;
    q_ = q;
    if (on_step_)
      on_step_(q_, t0 + s * duration);
  }
  return "";
}

std::string SceneArm::move(const UnitMove& m) {
  // A straight move passes through the unit's intermediate points.
  std::vector<Joints> path = m.via;
  path.push_back(m.to);
  Joints from = m.from;
  const double share = m.duration / static_cast<double>(path.size());
  for (size_t i = 0; i < path.size(); ++i) {
    if (std::string why = step_to(from, path[i], t_ + i * share, share); !why.empty())
      return why;
    from = path[i];
  }
  t_ += m.duration;
  q_ = m.to;
  ++moves_;
  return "";
}

void SceneArm::grip(bool close, double duration, bool first) {
  (void)first;
  closed_ = close;
  t_ += duration;
  if (on_step_)
    on_step_(q_, t_);
}

void SceneArm::dwell(double seconds) {
  t_ += seconds;
  if (on_step_)
    on_step_(q_, t_);
}

void SceneArm::note(int file_line, const std::string& text) {
  notes_.push_back("line " + std::to_string(file_line) + ": " + text);
}

}  // namespace vdt
