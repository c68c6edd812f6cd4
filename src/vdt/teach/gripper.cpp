#include "vdt/teach/gripper.hpp"

#include <algorithm>

namespace vdt {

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
  const double finger_length = finger.geometry.empty() ? 0.045 : finger.geometry.front().size.x();
  const double finger_height = finger.geometry.empty() ? 0.020 : finger.geometry.front().size.z();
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
  const double step = std::max(resolution, std::min(0.002, 0.5 * extent.minCoeff()));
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
