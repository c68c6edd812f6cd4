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

namespace {

// A pushed part may sink this far [m] into what it slides on (the table, a
// part below it) or touches at the start without the push counting as blocked.
constexpr double kPushTolerance = 1e-6;

// One trial of the jaws at a travel: the robot's fingers at `travel` (both),
// the pushed part (if any) moved with its finger. Poses the world.
class JawTrial {
 public:
  JawTrial(const RobotModel& robot, CollisionWorld& world, const Joints& q, const GripperState& g,
           RobotFrames& scratch)
      : robot_(robot), world_(world), q_(q), g_(g), scratch_(scratch) {
    // The part a finger pushes: touched by that finger alone.
    for (int f = 0; f < 2; ++f)
      if (g.touching[f] && !g.touching[1 - f] && g.touched_object[f] >= 0 && !g.stalled) {
        pusher_ = f;
        pushed_body_ = world.object_body(g.touched_object[f]);
        X_WO_start_ = world.pose(pushed_body_);
        forward_kinematics(robot, q, g.travel, scratch);
        p_WF_start_ = scratch.X_WL[robot.finger_index[f]].translation();
      }
  }
  int pusher() const { return pusher_; }

  // Poses the fingers at `travel` and the pushed part with its finger.
  void pose(double travel) {
    forward_kinematics(robot_, q_, {travel, travel}, scratch_);
    for (int f = 0; f < 2; ++f)
      world_.set_pose(robot_.finger_index[f], scratch_.X_WL[robot_.finger_index[f]]);
    if (pusher_ < 0)
      return;
    Isometry3d X = X_WO_start_;
    X.translation() += scratch_.X_WL[robot_.finger_index[pusher_]].translation() - p_WF_start_;
    world_.set_pose(pushed_body_, X);
  }

  // The object finger f enters (other than the pushed one), or -1.
  int finger_hit(int f) const {
    const int finger_body = robot_.finger_index[f];
    for (int o = world_.num_robot_bodies(); o < world_.num_bodies(); ++o) {
      const int object = o - world_.num_robot_bodies();
      if (object != g_.held && (o != pushed_body_ || f != pusher_) && world_.collide(finger_body, o))
        return object;
    }
    return -1;
  }

  // Whether the pushed part sinks into the table, another object or a robot
  // body other than the fingers.
  bool push_blocked() const {
    if (pusher_ < 0)
      return false;
    if (world_.table_clearance(pushed_body_) < -kPushTolerance)
      return true;
    for (int b = 0; b < world_.num_bodies(); ++b) {
      // The fingers' contacts are finger_hit's; the other finger's is the grasp.
      if (b == pushed_body_ || b == robot_.finger_index[0] || b == robot_.finger_index[1])
        continue;
      if (world_.collide(pushed_body_, b) && world_.penetration(pushed_body_, b) > kPushTolerance)
        return true;
    }
    return false;
  }

  // Whether the jaws can be at `travel`: no finger enters an object and the push is free.
  bool free_at(double travel) {
    pose(travel);
    return finger_hit(0) < 0 && finger_hit(1) < 0 && !push_blocked();
  }

 private:
  const RobotModel& robot_;
  CollisionWorld& world_;
  const Joints& q_;
  const GripperState& g_;
  RobotFrames& scratch_;
  int pusher_ = -1;
  int pushed_body_ = -1;
  Isometry3d X_WO_start_ = Isometry3d::Identity();
  Vector3d p_WF_start_ = Vector3d::Zero();
};

// After the jaws stopped at the last free travel: which finger touches what at
// `blocked_travel`, and whether the push (or a fixture) stalled them.
void record_stop(const Scene& scene, JawTrial& trial, double blocked_travel, GripperState& g) {
  trial.pose(blocked_travel);
  const bool pushed_blocked = trial.push_blocked();
  for (int f = 0; f < 2; ++f) {
    const int hit = trial.finger_hit(f);
    if (hit >= 0 && !g.touching[f]) {
      g.touching[f] = true;
      g.touched_object[f] = hit;
    }
  }
  // A finger that touches alone stalls the jaws unless it can push the part.
  const int alone = g.touching[0] == g.touching[1] ? -1 : (g.touching[0] ? 0 : 1);
  if (pushed_blocked ||
      (alone >= 0 && (trial.pusher() == alone || !scene.objects[g.touched_object[alone]].movable ||
                      g.touched_object[alone] == g.held)))
    g.stalled = true;
}

}  // namespace

bool close_fingers(const RobotModel& robot, const Scene& scene, CollisionWorld& world,
                   const Joints& q, GripperState& g, double step, double resolution,
                   RobotFrames& scratch) {
  const auto stopped = [&] {
    return g.stalled || (g.touching[0] && g.touching[1]) || g.travel[0] <= 0;
  };
  if (!stopped()) {
    // Both jaws at one travel about the hand's centre plane.
    const double travel = std::max(g.travel[0], g.travel[1]);
    JawTrial trial(robot, world, q, g, scratch);
    const double next = std::max(0.0, travel - step);
    if (trial.free_at(next)) {
      g.travel = {next, next};
    } else {
      double lo = next, hi = travel;  // lo blocked, hi free
      while (hi - lo > resolution) {
        const double mid = 0.5 * (lo + hi);
        (trial.free_at(mid) ? hi : lo) = mid;
      }
      record_stop(scene, trial, lo, g);
      trial.pose(hi);
      g.travel = {hi, hi};
    }
  }
  forward_kinematics(robot, q, g.travel, scratch);
  world.set_robot(scratch);
  return stopped();
}

Vector3d finger_size(const RobotModel& robot) {
  const Component& finger = robot.components[robot.finger_index[0]];
  if (finger.geometry.empty())
    return {kDefaultFingerLength, 0.008, kDefaultFingerHeight};
  if (robot.closed_form())
    return finger.geometry.front().size;
  RobotFrames frames;
  frames.resize(robot);
  forward_kinematics(robot, robot.zero_joints(), 0.0, frames);
  const Isometry3d X_TF = frames.X_WT.inverse() * frames.X_WL[robot.finger_index[0]];
  AlignedBox3d box;
  for (const Geometry& g : finger.geometry) {
    const Isometry3d X_TG = X_TF * g.X_LG;
    if (g.shape == Geometry::Shape::Mesh) {
      for (const Vector3d& v : component_mesh(finger, g)->vertices_O)
        box.extend(X_TG * v);
      continue;
    }
    const Vector3d h = g.half_extents();
    for (int c = 0; c < 8; ++c)
      box.extend(X_TG * Vector3d((c & 1) ? h.x() : -h.x(), (c & 2) ? h.y() : -h.y(),
                                 (c & 4) ? h.z() : -h.z()));
  }
  return box.sizes();
}

int attach_grasped(const RobotModel& robot, const Scene& scene, const CollisionWorld& world,
                   const Isometry3d& X_WT, GripperState& g) {
  const int o = g.touched_object[0];
  if (o < 0 || o != g.touched_object[1] || !scene.objects[o].movable)
    return -1;
  // The grasp zone: the box between the fingers (paper section 3.3), in T.
  const Vector3d size = finger_size(robot);
  const double finger_length = size.x(), finger_height = size.z();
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

double finger_step(const RobotModel& robot) {
  return finger_step_at(robot.finger_speed);
}

int close_gripper(const RobotModel& robot, const Scene& scene, CollisionWorld& world,
                  const Joints& q, GripperState& g, const GripperOptions& options,
                  RobotFrames& scratch) {
  if (g.held >= 0)
    return g.held;
  g.touching = {false, false};
  g.touched_object = {-1, -1};
  g.stalled = false;
  // Both fingers together travel at most the full opening: a bounded loop
  // (a contact or a stall ends it early; each stop adds at most one step).
  const double step = options.finger_step > 0 ? options.finger_step : finger_step(robot);
  const double half_max = 0.5 * robot.max_opening;
  const int max_steps = static_cast<int>(std::ceil(half_max / step)) + 4;
  for (int i = 0; i < max_steps; ++i)
    if (close_fingers(robot, scene, world, q, g, step, options.resolution, scratch))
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
  g.stalled = false;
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
    if ((p_H.head<2>() - hole.hole_offset).norm() < hole.hole_radius &&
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
