#include "vdt/verify/verify.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "vdt/core/units.hpp"

namespace vdt {

bool VerifyReport::ok() const {
  if (!problems.empty())
    return false;
  for (const GoalResult& g : goals)
    if (!g.met)
      return false;
  return true;
}

namespace {

std::string mm(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f mm", m_to_mm(m));
  return buf;
}

// Replay state: the world, the gripper and the collision pairs in contact at
// the previous configuration (so a lasting collision is one problem).
struct Replay {
  const Program& program;
  const Scene& scene;
  const RobotModel& robot;
  const VerifyOptions& options;
  CollisionWorld world;
  RobotCollisionRules rules;
  RobotFrames frames, scratch;
  GripperState gripper;
  VerifyReport report;
  std::map<std::pair<int, int>, size_t> active;  // pair -> index of its problem
  std::vector<bool> joint_active = std::vector<bool>(kNumJoints, false);

  Replay(const Program& p, const Scene& s, const RobotModel& r, const VerifyOptions& o)
      : program(p), scene(s), robot(r), options(o), world(r, s.objects), rules(r, world) {
    frames.resize(robot);
    scratch.resize(robot);
    gripper.travel = {0.5 * robot.max_opening, 0.5 * robot.max_opening};
  }

  void pose(const Joints& q) {
    forward_kinematics(robot, q, gripper.travel, frames);
    world.set_robot(frames);
    if (gripper.held >= 0)
      world.set_pose(world.object_body(gripper.held), frames.X_WT * gripper.X_TO);
  }

  // Checks one configuration of the replay.
  void check(const Joints& q, double t, int waypoint) {
    ++report.configurations_checked;
    for (int j = 0; j < kNumJoints; ++j) {
      const bool out = q[j] < robot.lower[j] - 1e-9 || q[j] > robot.upper[j] + 1e-9;
      if (out && !joint_active[j]) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "%s %.2f deg outside [%.1f, %.1f]",
                      robot.joint_names[j].c_str(), rad_to_deg(q[j]), rad_to_deg(robot.lower[j]),
                      rad_to_deg(robot.upper[j]));
        const double excess = q[j] < robot.lower[j] ? robot.lower[j] - q[j] : q[j] - robot.upper[j];
        report.problems.push_back(
            {"joint_limit", t, waypoint, {robot.joint_names[j]}, excess, buf});
      }
      joint_active[j] = out;
    }
    pose(q);
    std::map<std::pair<int, int>, size_t> now;
    for (const auto& [pair, depth] : rules.all_collisions(world, gripper.held)) {
      if (depth <= options.penetration_tolerance)
        continue;
      const auto key = std::make_pair(pair.a, pair.b);
      if (auto it = active.find(key); it != active.end()) {
        VerifyProblem& p = report.problems[it->second];
        p.value = std::max(p.value, depth);
        p.message = p.parts[0] + " penetrates " + p.parts[1] + " by up to " + mm(p.value);
        now[key] = it->second;
        continue;
      }
      VerifyProblem p{"collision", t, waypoint, {world.name(pair.a), world.name(pair.b)},
                      depth,       ""};
      p.message = p.parts[0] + " penetrates " + p.parts[1] + " by up to " + mm(depth);
      report.problems.push_back(p);
      now[key] = report.problems.size() - 1;
    }
    active = std::move(now);
  }

  // Moves from q0 to the waypoint, in steps no longer than the limits.
  void move(const Joints& q0, const Waypoint& w, double t0, int index, Joints& q_out) {
    const Isometry3d X0 = tool_pose(robot, q0), X1 = tool_pose(robot, w.q);
    if (w.motion == Motion::Straight) {
      const double length = (X1.translation() - X0.translation()).norm();
      const double angle = rotation_angle_between(X0.linear(), X1.linear());
      const int n = std::max(1, static_cast<int>(std::ceil(std::max(
                                    length / options.max_step, angle / options.max_joint_step))));
      Joints q = q0;
      for (int k = 1; k <= n; ++k) {
        const double s = static_cast<double>(k) / n;
        Isometry3d X = Isometry3d::Identity();
        X.translation() = X0.translation() + s * (X1.translation() - X0.translation());
        X.linear() = Quaterniond(X0.linear()).slerp(s, Quaterniond(X1.linear())).toRotationMatrix();
        const IkResult ik = solve_ik(robot, project_to_5dof(X, q[0]), q);
        const double t = t0 + s * (w.t - t0);
        if (!ik.ok()) {
          report.problems.push_back({"unreachable",
                                     t,
                                     index,
                                     {},
                                     ik.excess(),
                                     "straight line leaves the reach: " + ik.message(robot)});
          q = w.q;
          break;
        }
        q = ik.q;
        check(q, t, index);
      }
      q_out = w.q;
      return;
    }
    // Joint interpolation: the TCP path length estimated through its midpoint.
    Joints mid;
    double dq = 0;
    for (int j = 0; j < kNumJoints; ++j) {
      mid[j] = 0.5 * (q0[j] + w.q[j]);
      dq = std::max(dq, std::abs(w.q[j] - q0[j]));
    }
    const Vector3d pm = tool_pose(robot, mid).translation();
    const double path = (pm - X0.translation()).norm() + (X1.translation() - pm).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(
                                  std::max(path / options.max_step, dq / options.max_joint_step))));
    for (int k = 1; k <= n; ++k) {
      const double s = static_cast<double>(k) / n;
      Joints q;
      for (int j = 0; j < kNumJoints; ++j)
        q[j] = q0[j] + s * (w.q[j] - q0[j]);
      check(q, t0 + s * (w.t - t0), index);
    }
    q_out = w.q;
  }

  void close_gripper(const Joints& q, const GripperEvent& e) {
    gripper.touching = {false, false};
    gripper.touched_object = {-1, -1};
    const double step = 0.5 * options.grip_speed / 120.0;  // as at a 120 Hz tracker
    for (int i = 0; i < 100000; ++i)
      if (close_fingers(robot, world, q, gripper, step, 1e-6, scratch))
        break;
    const int held = attach_grasped(robot, scene, world, tool_pose(robot, q), gripper);
    const std::string got = held >= 0 ? scene.objects[held].name : "nothing";
    if (!e.object.empty() && got != e.object)
      report.problems.push_back({"grasp",
                                 e.t,
                                 e.waypoint,
                                 {e.object},
                                 0,
                                 "expected to grasp " + e.object + ", grasped " + got});
    pose(q);
  }

  void open_gripper(const Joints& q, const GripperEvent& e) {
    if (gripper.held >= 0) {
      const int o = gripper.held;
      gripper.held = -1;
      const bool guided = in_a_hole(o);
      const double fall = settle_object(world, o, 1e-6);
      // A part let go inside a hole slides down it: that is an insertion, not a drop.
      if (fall > options.drop_tolerance && !guided) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "%s fell %.1f mm when released",
                      scene.objects[o].name.c_str(), m_to_mm(fall));
        report.problems.push_back({"dropped", e.t, e.waypoint, {scene.objects[o].name}, fall, buf});
      }
    }
    gripper.travel = {0.5 * robot.max_opening, 0.5 * robot.max_opening};
    pose(q);
  }

  // Whether object o's bottom centre lies inside some hole (within its radius
  // of the axis, between its floor and its mouth).
  bool in_a_hole(int o) const {
    const Vector3d p = world.pose(world.object_body(o)).translation();
    for (size_t h = 0; h < scene.objects.size(); ++h) {
      const SceneObject& hole = scene.objects[h];
      if (!hole.has_hole() || static_cast<int>(h) == o)
        continue;
      const Isometry3d& X_WH = world.pose(world.object_body(static_cast<int>(h)));
      const Vector3d p_H = X_WH.inverse() * p;
      if (p_H.head<2>().norm() < hole.hole_radius &&
          p_H.z() >= hole.size.z() - hole.hole_depth - 1e-6 && p_H.z() <= hole.size.z() + 1e-6)
        return true;
    }
    return false;
  }

  // Parts released but resting on nothing.
  void check_floating(double t, int waypoint) {
    for (size_t i = 0; i < scene.objects.size(); ++i) {
      const int o = static_cast<int>(i);
      if (!scene.objects[i].movable || o == gripper.held)
        continue;
      const int b = world.object_body(o);
      bool supported = world.table_clearance(b) <= options.resting_tolerance;
      for (size_t k = 0; k < scene.objects.size() && !supported; ++k) {
        if (k == i)
          continue;
        const int kb = world.object_body(static_cast<int>(k));
        if (world.aabb(kb).min().z() < world.aabb(b).min().z() &&
            world.distance(b, kb) <= options.resting_tolerance)
          supported = true;
      }
      if (!supported) {
        const double h = world.table_clearance(b);
        report.problems.push_back(
            {"floating",
             t,
             waypoint,
             {scene.objects[i].name},
             h,
             scene.objects[i].name + " rests on nothing (" + mm(h) + " above the table)"});
      }
    }
  }
};

}  // namespace

VerifyReport verify_program(const Program& program, const Scene& scene, const RobotModel& robot,
                            const VerifyOptions& options) {
  Replay r(program, scene, robot, options);
  Joints q = scene.initial_joints;
  r.check(q, 0, -1);
  // Events by waypoint, in program order.
  std::multimap<int, const GripperEvent*> events;
  for (const GripperEvent& e : program.events)
    events.emplace(e.waypoint, &e);
  double t = 0;
  for (size_t i = 0; i < program.waypoints.size(); ++i) {
    const Waypoint& w = program.waypoints[i];
    r.move(q, w, t, static_cast<int>(i), q);
    t = w.t;
    const auto [first, last] = events.equal_range(static_cast<int>(i));
    for (auto it = first; it != last; ++it) {
      if (it->second->action == GripperAction::Close)
        r.close_gripper(q, *it->second);
      else
        r.open_gripper(q, *it->second);
    }
  }
  r.check_floating(t, static_cast<int>(program.waypoints.size()) - 1);
  r.report.goals = check_goals(scene, r.world, options);
  for (size_t i = 0; i < scene.objects.size(); ++i)
    r.report.final_object_poses.push_back(r.world.pose(r.world.object_body(static_cast<int>(i))));
  return r.report;
}

std::function<bool(const Program&, int, int)> replay_shortcut_check(const Program& program,
                                                                    const Scene& scene,
                                                                    const RobotModel& robot,
                                                                    const VerifyOptions& options) {
  // The world after each waypoint's events, from one replay of the events.
  struct Snapshot {
    std::vector<Isometry3d> object_poses;
    GripperState gripper;
  };
  // The check outlives its arguments (callers pass temporaries): it owns copies,
  // and the replay refers to those.
  struct Holder {
    Program program;
    Scene scene;
    RobotModel robot;
    VerifyOptions options;
    Replay replay;
    Holder(const Program& p, const Scene& s, const RobotModel& r, const VerifyOptions& o)
        : program(p), scene(s), robot(r), options(o), replay(program, scene, robot, options) {}
  };
  auto holder = std::make_shared<Holder>(program, scene, robot, options);
  std::shared_ptr<Replay> replay(holder, &holder->replay);
  auto snapshots = std::make_shared<std::vector<Snapshot>>();
  auto snapshot_of = std::make_shared<std::vector<int>>(program.waypoints.size(), 0);
  const auto take = [&]() {
    Snapshot s;
    for (size_t i = 0; i < scene.objects.size(); ++i)
      s.object_poses.push_back(replay->world.pose(replay->world.object_body(static_cast<int>(i))));
    s.gripper = replay->gripper;
    snapshots->push_back(std::move(s));
  };
  take();
  std::multimap<int, const GripperEvent*> events;
  for (const GripperEvent& e : program.events)
    events.emplace(e.waypoint, &e);
  for (size_t i = 0; i < program.waypoints.size(); ++i) {
    const auto [first, last] = events.equal_range(static_cast<int>(i));
    if (first != last) {
      replay->pose(program.waypoints[i].q);
      for (auto it = first; it != last; ++it) {
        if (it->second->action == GripperAction::Close)
          replay->close_gripper(program.waypoints[i].q, *it->second);
        else
          replay->open_gripper(program.waypoints[i].q, *it->second);
      }
      take();
    }
    (*snapshot_of)[i] = static_cast<int>(snapshots->size()) - 1;
  }
  const int n_objects = static_cast<int>(scene.objects.size());
  return [replay, snapshots, snapshot_of, n_objects](const Program& p, int from, int to) {
    const Snapshot& s = (*snapshots)[(*snapshot_of)[from]];
    for (int i = 0; i < n_objects; ++i)
      replay->world.set_pose(replay->world.object_body(i), s.object_poses[i]);
    replay->gripper = s.gripper;
    replay->report.problems.clear();
    replay->active.clear();
    replay->joint_active.assign(kNumJoints, false);
    Joints q;
    replay->move(p.waypoints[from].q, p.waypoints[to], p.waypoints[from].t, to, q);
    return replay->report.problems.empty();
  };
}

std::vector<GoalResult> check_goals(const Scene& scene, const CollisionWorld& world,
                                    const VerifyOptions& options) {
  std::vector<GoalResult> out;
  char buf[200];
  for (const Goal& goal : scene.goals) {
    GoalResult res;
    res.goal = goal;
    const int oi = scene.find(goal.object);
    const int ob = world.object_body(oi);
    const Isometry3d& X_WO = world.pose(ob);
    switch (goal.type) {
      case GoalType::OnTopOf: {
        // Resting: the bottom face on the support's top face; centred within tolerance.
        const int si = scene.find(goal.support);
        const Isometry3d& X_WS = world.pose(world.object_body(si));
        const Vector3d top = X_WS * Vector3d(0, 0, scene.objects[si].height());
        const Vector3d bottom = X_WO.translation();
        const double gap = bottom.z() - top.z();
        res.error = (bottom - top).head<2>().norm();
        res.met = res.error <= goal.tolerance && std::abs(gap) <= options.resting_tolerance;
        std::snprintf(buf, sizeof buf, "%s on %s: off centre %.3f mm (tolerance %.3f), gap %.3f mm",
                      goal.object.c_str(), goal.support.c_str(), m_to_mm(res.error),
                      m_to_mm(goal.tolerance), m_to_mm(gap));
        break;
      }
      case GoalType::Inside: {
        // Coaxial with the hole, at its bottom.
        const int hi = scene.find(goal.hole);
        const SceneObject& h = scene.objects[hi];
        const Isometry3d& X_WH = world.pose(world.object_body(hi));
        const Vector3d axis = X_WH.linear().col(2);
        const Vector3d floor = X_WH * Vector3d(0, 0, h.size.z() - h.hole_depth);
        const Vector3d r = X_WO.translation() - floor;
        const double along = r.dot(axis);
        const double offset = (r - along * axis).norm();
        const double top_offset = [&] {
          const Vector3d rt = X_WO * Vector3d(0, 0, scene.objects[oi].height()) - floor;
          return (rt - rt.dot(axis) * axis).norm();
        }();
        res.error = std::max(offset, top_offset);
        res.met = res.error <= goal.tolerance && std::abs(along) <= options.resting_tolerance;
        std::snprintf(
            buf, sizeof buf,
            "%s in %s: axis offset %.3f mm (tolerance %.3f), %.3f mm above the hole's bottom",
            goal.object.c_str(), goal.hole.c_str(), m_to_mm(res.error), m_to_mm(goal.tolerance),
            m_to_mm(along));
        break;
      }
      case GoalType::Touching: {
        double worst = 0;
        std::string parts;
        bool met = true;
        for (const std::string& w : goal.with) {
          const int wb = world.object_body(scene.find(w));
          const double gap = world.distance(ob, wb);
          const double pen = world.collide(ob, wb) ? world.penetration(ob, wb) : 0.0;
          const double err = std::max(gap, pen);
          worst = std::max(worst, err);
          met = met && gap <= goal.tolerance && pen <= goal.tolerance;
          char one[96];
          std::snprintf(one, sizeof one, "%s%s gap %.3f mm", parts.empty() ? "" : ", ", w.c_str(),
                        m_to_mm(pen > 0 ? -pen : gap));
          parts += one;
        }
        res.error = worst;
        res.met = met;
        std::snprintf(buf, sizeof buf, "%s touching: %s (tolerance %.3f mm)", goal.object.c_str(),
                      parts.c_str(), m_to_mm(goal.tolerance));
        break;
      }
      case GoalType::At: {
        const double d = (X_WO.translation() - goal.X_WO.translation()).norm();
        const double a = rotation_angle_between(X_WO.linear(), goal.X_WO.linear());
        res.error = d;
        res.met = d <= goal.tolerance && a <= goal.tolerance_angle;
        std::snprintf(buf, sizeof buf, "%s at goal: %.3f mm, %.3f deg off", goal.object.c_str(),
                      m_to_mm(d), rad_to_deg(a));
        break;
      }
    }
    res.detail = buf;
    out.push_back(res);
  }
  return out;
}

nlohmann::ordered_json report_to_json(const VerifyReport& report, const Scene& scene) {
  using J = nlohmann::ordered_json;
  const auto r6 = [](double v) { return std::round(v * 1e6) / 1e6; };
  J problems = J::array();
  for (const VerifyProblem& p : report.problems) {
    J parts = J::array();
    for (const auto& s : p.parts)
      parts.push_back(s);
    J jp = {{"kind", p.kind}, {"t", r6(p.t)}, {"waypoint", p.waypoint}, {"parts", parts}};
    if (p.kind == "joint_limit")
      jp["excess_deg"] = r6(rad_to_deg(p.value));
    else if (p.kind == "collision")
      jp["penetration_mm"] = r6(m_to_mm(p.value));
    else
      jp["distance_mm"] = r6(m_to_mm(p.value));
    jp["message"] = p.message;
    problems.push_back(jp);
  }
  static const char* kTypes[] = {"on_top_of", "inside", "touching", "at"};
  J goals = J::array();
  for (const GoalResult& g : report.goals) {
    J jg = {{"type", kTypes[static_cast<int>(g.goal.type)]}, {"object", g.goal.object}};
    if (!g.goal.support.empty())
      jg["support"] = g.goal.support;
    if (!g.goal.hole.empty())
      jg["hole"] = g.goal.hole;
    if (!g.goal.with.empty())
      jg["with"] = g.goal.with;
    jg["met"] = g.met;
    jg["error_mm"] = r6(m_to_mm(g.error));
    jg["tolerance_mm"] = r6(m_to_mm(g.goal.tolerance));
    jg["detail"] = g.detail;
    goals.push_back(jg);
  }
  J objects = J::object();
  for (size_t i = 0; i < report.final_object_poses.size(); ++i) {
    const ObjectPlacement p = placement(report.final_object_poses[i]);
    objects[scene.objects[i].name] = {
        {"position",
         {r6(m_to_mm(p.position.x())), r6(m_to_mm(p.position.y())), r6(m_to_mm(p.position.z()))}},
        {"rpy", {r6(rad_to_deg(p.rpy.x())), r6(rad_to_deg(p.rpy.y())), r6(rad_to_deg(p.rpy.z()))}}};
  }
  return {{"ok", report.ok()},
          {"configurations_checked", report.configurations_checked},
          {"problems", problems},
          {"goals", goals},
          {"objects", objects}};
}

}  // namespace vdt
