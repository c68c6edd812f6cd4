#include "vdt/verify/verify.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "vdt/core/units.hpp"
#include "vdt/sim/cell.hpp"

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

// A joint this far past its range is outside it [rad] (float noise is not).
constexpr double kJointRangeSlack = 1e-9;

// Replay state: the simulated cell and the collision pairs in contact at the
// previous configuration (so a lasting collision is one problem).
struct Replay {
  const VerifyOptions& options;
  Cell cell;
  MotionOptions motion;
  GripperOptions gripper;
  VerifyReport report;
  CollisionTracker collisions;
  std::vector<bool> joint_active;

  Replay(const Scene& s, const RobotModel& r, const VerifyOptions& o)
      : options(o), cell(r, s), motion{o.max_step, o.max_joint_step},
        gripper(verify_gripper_options(r, o)), joint_active(r.dof(), false) {}

  // A joint outside its range starts a problem; one lasting is the same problem.
  void check_joints(const Joints& q, double t, int waypoint) {
    const RobotModel& robot = cell.robot();
    for (int j = 0; j < robot.dof(); ++j) {
      const bool out =
          q[j] < robot.lower[j] - kJointRangeSlack || q[j] > robot.upper[j] + kJointRangeSlack;
      if (out && !joint_active[j]) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "%s %.2f deg outside [%.1f, %.1f]",
                      robot.joint_names[j].c_str(), rad_to_deg(q[j]), rad_to_deg(robot.lower[j]),
                      rad_to_deg(robot.upper[j]));
        const double excess = q[j] < robot.lower[j] ? robot.lower[j] - q[j] : q[j] - robot.upper[j];
        report.problems.push_back(
            {ProblemKind::JointLimit, t, waypoint, {robot.joint_names[j]}, excess, buf});
      }
      joint_active[j] = out;
    }
  }

  // Checks one configuration of the replay.
  void check(const Joints& q, double t, int waypoint) {
    ++report.configurations_checked;
    check_joints(q, t, waypoint);
    cell.pose(q);
    collisions.check(cell.world, cell.rules, cell.gripper.held, options.penetration_tolerance, t,
                     waypoint, report.problems);
  }

  // Moves from q0 to the waypoint as sim/motion.hpp moves the arm.
  void move(const Joints& q0, const Waypoint& w, double t0, int index) {
    const auto failure = for_each_motion_step(cell.robot(), q0, w.q, w.motion, motion,
                                              [&](const Joints& q, double s) {
                                                check(q, t0 + s * (w.t - t0), index);
                                                return true;
                                              });
    if (failure)
      report.problems.push_back(
          {ProblemKind::Unreachable,
           w.t,
           index,
           {},
           failure->excess(),
           "straight line leaves the reach: " + failure->message(cell.robot())});
    // The events act at the waypoint's joints (the world is posed at the last step).
    cell.q = w.q;
  }

  // The events at one waypoint; a GO is checked where the fingers opened to.
  void run_events(EventsByWaypoint::const_iterator first, EventsByWaypoint::const_iterator last,
                  double t, int waypoint) {
    bool opened = false;
    const auto on_close = [&](const GripperEvent& e, int held) {
      const std::string got = held >= 0 ? cell.scene().objects[held].name : "nothing";
      if (!e.object.empty() && got != e.object)
        report.problems.push_back({ProblemKind::Grasp,
                                   e.t,
                                   e.waypoint,
                                   {e.object},
                                   0,
                                   "expected to grasp " + e.object + ", grasped " + got});
    };
    const auto on_open = [&](const GripperEvent& e, const Release& r) {
      opened = true;
      Problem p;
      if (dropped_problem(cell.scene(), r, e.t, e.waypoint, options.drop_tolerance, &p))
        report.problems.push_back(p);
    };
    cell.run_events(first, last, gripper, on_close, on_open);
    if (opened)
      check(cell.q, t, waypoint);
  }
};

}  // namespace

GripperOptions verify_gripper_options(const RobotModel& robot, const VerifyOptions& options) {
  GripperOptions g;
  g.finger_step = finger_step_at(options.grip_speed > 0 ? options.grip_speed : robot.finger_speed);
  return g;
}

VerifyReport verify_program(const Program& program, const Scene& scene, const RobotModel& robot,
                            const VerifyOptions& options) {
  Replay r(scene, robot, options);
  Joints q = scene.initial_joints;
  r.check(q, 0, -1);
  const EventsByWaypoint events = index_events(program);
  double t = 0;
  for (size_t i = 0; i < program.waypoints.size(); ++i) {
    const Waypoint& w = program.waypoints[i];
    r.move(q, w, t, static_cast<int>(i));
    q = w.q;
    t = w.t;
    const auto [first, last] = events.equal_range(static_cast<int>(i));
    r.run_events(first, last, t, static_cast<int>(i));
  }
  const int last_waypoint = static_cast<int>(program.waypoints.size()) - 1;
  for (Problem& p : floating_problems(scene, r.cell.world, r.cell.gripper.held, t, last_waypoint,
                                      options.resting_tolerance))
    r.report.problems.push_back(std::move(p));
  r.report.goals = check_goals(scene, r.cell.world, options.resting_tolerance);
  for (size_t i = 0; i < scene.objects.size(); ++i)
    r.report.final_object_poses.push_back(r.cell.object_pose(static_cast<int>(i)));
  return r.report;
}

namespace {

// The cell after each waypoint's events, from one replay of the events.
struct Snapshot {
  CollisionWorld world;
  GripperState gripper;
};

// The check outlives its arguments (callers pass temporaries): it owns copies,
// and the replay refers to those.
struct ShortcutReplay {
  Scene scene;
  RobotModel robot;
  VerifyOptions options;
  Replay replay;
  std::vector<Snapshot> snapshots;
  std::vector<int> snapshot_of;  // per waypoint: the snapshot after its events
  ShortcutReplay(const Program& p, const Scene& s, const RobotModel& r, const VerifyOptions& o)
      : scene(s), robot(r), options(o), replay(scene, robot, options) {
    Cell& cell = replay.cell;
    snapshots.push_back({cell.world, cell.gripper});
    snapshot_of.assign(p.waypoints.size(), 0);
    const EventsByWaypoint events = index_events(p);
    const auto ignore = [](const GripperEvent&, auto&&) {};
    for (size_t i = 0; i < p.waypoints.size(); ++i) {
      const auto [first, last] = events.equal_range(static_cast<int>(i));
      if (first != last) {
        cell.pose(p.waypoints[i].q);
        cell.run_events(first, last, replay.gripper, ignore, ignore);
        snapshots.push_back({cell.world, cell.gripper});
      }
      snapshot_of[i] = static_cast<int>(snapshots.size()) - 1;
    }
  }
};

}  // namespace

std::function<bool(const Program&, int, int)> replay_shortcut_check(const Program& program,
                                                                    const Scene& scene,
                                                                    const RobotModel& robot,
                                                                    const VerifyOptions& options) {
  auto holder = std::make_shared<ShortcutReplay>(program, scene, robot, options);
  return [holder](const Program& p, int from, int to) {
    Replay& replay = holder->replay;
    const Snapshot& s = holder->snapshots[holder->snapshot_of[from]];
    replay.cell.world.copy_poses_from(s.world);
    replay.cell.gripper = s.gripper;
    replay.report.problems.clear();
    replay.collisions.reset();
    replay.joint_active.assign(replay.cell.robot().dof(), false);
    replay.move(p.waypoints[from].q, p.waypoints[to], p.waypoints[from].t, to);
    return replay.report.problems.empty();
  };
}

nlohmann::ordered_json report_to_json(const VerifyReport& report, const Scene& scene) {
  using J = nlohmann::ordered_json;
  const auto r6 = [](double v) { return std::round(v * 1e6) / 1e6; };
  J problems = J::array();
  for (const Problem& p : report.problems)
    problems.push_back(problem_to_json(p));
  J goals = J::array();
  for (const GoalResult& g : report.goals)
    goals.push_back(goal_to_json(g));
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
