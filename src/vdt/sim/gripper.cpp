#include "vdt/sim/gripper.hpp"

#include <algorithm>
#include <cmath>

namespace vdt {

namespace {
// A finger without geometry in the robot description: the RV-M1's finger,
// 45 mm long and 20 mm high (data/robots/rv-m1.json) [m].
constexpr double kDefaultFingerLength = 0.045;
constexpr double kDefaultFingerHeight = 0.020;
// The longest step of a settling part between checks [m]: 2 mm, below the
// thinnest part of the bundled scenes, so nothing is passed through.
constexpr double kSettleStep = 0.002;
}  // namespace

bool close_fingers(const RobotModel& robot, CollisionWorld& world, const Joints& q, GripperState& g,
                   double step, double resolution, RobotFrames& scratch) {
  const int n_objects = world.num_bodies() - world.num_robot_bodies();
  for (int f = 0; f < 2; ++f) {
    if (g.touching[f] || g.travel[f] <= 0)
      continue;
    const int finger_body = robot.finger_index[f];
    // The object finger f enters at a travel, or -1.
    const auto hits = [&](double travel) {
      std::array<double, 2> t = g.travel;
      t[f] = travel;
      forward_kinematics(robot, q, t, scratch);
      world.set_pose(finger_body, scratch.X_WL[finger_body]);
      for (int o = 0; o < n_objects; ++o)
        if (o != g.held && world.collide(finger_body, world.object_body(o)))
          return o;
      return -1;
    };
    const double next = std::max(0.0, g.travel[f] - step);
    const int hit = hits(next);
    if (hit < 0) {
      g.travel[f] = next;
      continue;
    }
    double lo = next, hi = g.travel[f];  // lo collides, hi is free
    while (hi - lo > resolution) {
      const double mid = 0.5 * (lo + hi);
      (hits(mid) >= 0 ? lo : hi) = mid;
    }
    g.travel[f] = hi;
    g.touching[f] = true;
    g.touched_object[f] = hit;
  }
  forward_kinematics(robot, q, g.travel, scratch);
  world.set_robot(scratch);
  return (g.touching[0] || g.travel[0] <= 0) && (g.touching[1] || g.travel[1] <= 0);
}

int attach_grasped(const RobotModel& robot, const Scene& scene, const CollisionWorld& world,
                   const Isometry3d& X_WT, GripperState& g) {
  const int o = g.touched_object[0];
  if (o < 0 || o != g.touched_object[1] || !scene.objects[o].movable)
    return -1;
  // The grasp zone: the box between the fingers (paper section 3.3), in T.
  const Component& finger = robot.components[robot.finger_index[0]];
  const double finger_length =
      finger.geometry.empty() ? kDefaultFingerLength : finger.geometry.front().size.x();
  const double finger_height =
      finger.geometry.empty() ? kDefaultFingerHeight : finger.geometry.front().size.z();
  AlignedBox3d zone;
  for (int c = 0; c < 8; ++c) {
    const Vector3d corner_T((c & 1) ? -finger_length : 0.0, (c & 2) ? g.travel[0] : -g.travel[1],
                            (c & 4) ? 0.5 * finger_height : -0.5 * finger_height);
    zone.extend(X_WT * corner_T);
  }
  if (!zone.intersects(world.aabb(world.object_body(o))))
    return -1;
  g.held = o;
  g.X_TO = X_WT.inverse() * world.pose(world.object_body(o));
  return o;
}

int close_gripper(const RobotModel& robot, const Scene& scene, CollisionWorld& world,
                  const Joints& q, GripperState& g, const GripperOptions& options,
                  RobotFrames& scratch) {
  if (g.held >= 0)
    return g.held;
  g.touching = {false, false};
  g.touched_object = {-1, -1};
  // Both fingers together travel at most the full opening: a bounded loop.
  const double half_max = 0.5 * robot.max_opening;
  const int max_steps = static_cast<int>(std::ceil(half_max / options.finger_step)) + 2;
  for (int i = 0; i < max_steps; ++i)
    if (close_fingers(robot, world, q, g, options.finger_step, options.resolution, scratch))
      break;
  g.motion = GripperState::Motion::Idle;
  const int held = attach_grasped(robot, scene, world, scratch.X_WT, g);
  pose_robot(robot, world, q, g, scratch);
  return held;
}

Release open_gripper(const RobotModel& robot, const Scene& scene, CollisionWorld& world,
                     const Joints& q, GripperState& g, const GripperOptions& options,
                     RobotFrames& scratch) {
  Release r;
  if (g.held >= 0) {
    r.object = g.held;
    g.held = -1;
    // A part let go inside a hole slides down it: judged where it was let go.
    r.guided = in_a_hole(scene, world, r.object);
    r.fall = settle_object(world, r.object, options.resolution);
  }
  g.travel = {0.5 * robot.max_opening, 0.5 * robot.max_opening};
  g.touching = {false, false};
  g.touched_object = {-1, -1};
  g.motion = GripperState::Motion::Idle;
  pose_robot(robot, world, q, g, scratch);
  return r;
}

void pose_robot(const RobotModel& robot, CollisionWorld& world, const Joints& q,
                const GripperState& g, RobotFrames& frames) {
  forward_kinematics(robot, q, g.travel, frames);
  world.set_robot(frames);
  if (g.held >= 0)
    world.set_pose(world.object_body(g.held), frames.X_WT * g.X_TO);
}

bool in_a_hole(const Scene& scene, const CollisionWorld& world, int o) {
  // The hole's mouth and floor are matched within this [m].
  constexpr double kHoleEdgeTolerance = 1e-6;
  const Vector3d p = world.pose(world.object_body(o)).translation();
  for (size_t h = 0; h < scene.objects.size(); ++h) {
    const SceneObject& hole = scene.objects[h];
    if (!hole.has_hole() || static_cast<int>(h) == o)
      continue;
    const Isometry3d& X_WH = world.pose(world.object_body(static_cast<int>(h)));
    const Vector3d p_H = X_WH.inverse() * p;
    if (p_H.head<2>().norm() < hole.hole_radius &&
        p_H.z() >= hole.size.z() - hole.hole_depth - kHoleEdgeTolerance &&
        p_H.z() <= hole.size.z() + kHoleEdgeTolerance)
      return true;
  }
  return false;
}

ObjectPlacement placement(const Isometry3d& X_WO) {
  return {X_WO.translation(), matrix_to_rpy(X_WO.linear())};
}

double settle_object(CollisionWorld& world, int object, double resolution) {
  const int body = world.object_body(object);
  const Isometry3d X0 = world.pose(body);
  const double clearance = world.table_clearance(body);
  if (clearance <= 0)
    return 0;
  // Whether the object, dropped by d, is clear of the table and every other object.
  const auto free_at = [&](double d) {
    Isometry3d X = X0;
    X.translation().z() -= d;
    world.set_pose(body, X);
    if (clearance - d < 0)
      return false;
    for (int o = world.num_robot_bodies(); o < world.num_bodies(); ++o)
      if (o != body && world.collide(body, o))
        return false;
    return true;
  };
  // March down in steps no longer than half the object's smallest extent, so
  // it cannot jump through a thin part, then bisect the last step.
  const Vector3d extent = world.aabb(body).sizes();
  const double step = std::max(resolution, std::min(kSettleStep, 0.5 * extent.minCoeff()));
  double dropped = 0;
  while (dropped < clearance) {
    const double next = std::min(clearance, dropped + step);
    if (free_at(next)) {
      dropped = next;
      continue;
    }
    double lo = dropped, hi = next;
    while (hi - lo > resolution) {
      const double mid = 0.5 * (lo + hi);
      (free_at(mid) ? lo : hi) = mid;
    }
    dropped = lo;
    break;
  }
  Isometry3d X = X0;
  X.translation().z() -= dropped;
  world.set_pose(body, X);
  return dropped;
}

}  // namespace vdt
