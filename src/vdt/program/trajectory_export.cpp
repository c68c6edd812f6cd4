#include "vdt/program/trajectory_export.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

#include "vdt/core/error.hpp"
#include "vdt/core/units.hpp"
#include "vdt/program/program_json.hpp"
#include "vdt/program/timing.hpp"

namespace vdt {

namespace {

/// Decimals written: 1e-6 s, deg, mm, rad, m.
constexpr int kDecimals = 6;
/// URScript's default accelerations (UR Script Manual, movej and movel):
/// 1.4 rad/s^2 for joint moves, 1.2 m/s^2 for straight ones.
constexpr double kUrJointAcceleration = 1.4;
constexpr double kUrToolAcceleration = 1.2;
/// Speeds of a move with no taught time (the move to the first waypoint):
/// URScript's defaults, 1.05 rad/s for movej and 0.25 m/s for movel.
constexpr double kUrDefaultJointSpeed = 1.05;
constexpr double kUrDefaultToolSpeed = 0.25;
/// Slowest speed written, so that a waypoint taught at rest still moves:
/// 0.01 rad/s and 1 mm/s.
constexpr double kMinJointSpeed = 0.01;
constexpr double kMinToolSpeed = 0.001;
/// Top tool speed of a straight move [m/s]: the drive unit's path speed
/// (program/timing.hpp), also UR's usual 1 m/s limit.
constexpr double kMaxToolSpeed = kUnitTopPathSpeed;

std::string number(double value, int decimals = kDecimals) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, internal::round_decimals(value, decimals),
                                 std::chars_format::fixed, decimals);
  return std::string(buf, res.ptr);
}

// A joint value at the boundary: degrees, or millimetres for a prismatic joint.
double boundary(const RobotModel& robot, int j, double q) {
  return robot.joint_prismatic[j] ? m_to_mm(q) : rad_to_deg(q);
}

double event_time(const RobotModel& robot, const GripperEvent& e) {
  return e.action == GripperAction::Close ? e.grip.start_time : robot.go_time;
}

}  // namespace

std::vector<double> trajectory_times(const Program& program, const RobotModel& robot, int speed) {
  std::vector<double> t(program.waypoints.size(), 0.0);
  for (size_t i = 1; i < t.size(); ++i) {
    t[i] = t[i - 1] + unit_segment_time(program.waypoints[i - 1], program.waypoints[i], speed,
                                        &robot.joint_speed);
    for (const GripperEvent& e : program.events)
      if (e.waypoint == static_cast<int>(i - 1))
        t[i] += event_time(robot, e);
  }
  return t;
}

std::string export_joint_csv(const Program& program, const RobotModel& robot, int speed) {
  std::string out = "t_s";
  for (const std::string& name : robot.joint_names) {
    out += ',';
    out += name;
  }
  out += '\n';
  const std::vector<double> t = trajectory_times(program, robot, speed);
  for (size_t i = 0; i < t.size(); ++i) {
    out += number(t[i]);
    for (int j = 0; j < robot.dof(); ++j) {
      out += ',';
      out += number(boundary(robot, j, program.waypoints[i].q[j]));
    }
    out += '\n';
  }
  return out;
}

std::string export_joint_json(const Program& program, const RobotModel& robot, int speed) {
  using nlohmann::ordered_json;
  ordered_json j;
  j["format"] = "vdt-joint-trajectory";
  j["version"] = 1;
  j["units"] = {{"time", "s"}, {"angle", "deg"}, {"length", "mm"}};
  j["robot"] = {{"name", robot.name}, {"urdf", program.robot_urdf}, {"tool_link", program.tool_link}};
  j["joint_names"] = robot.joint_names;
  ordered_json kinds = ordered_json::array();
  for (int k = 0; k < robot.dof(); ++k)
    kinds.push_back(robot.joint_prismatic[k] ? "prismatic" : "revolute");
  j["joint_kinds"] = kinds;
  const std::vector<double> t = trajectory_times(program, robot, speed);
  ordered_json points = ordered_json::array();
  for (size_t i = 0; i < t.size(); ++i) {
    ordered_json q = ordered_json::array();
    for (int k = 0; k < robot.dof(); ++k)
      q.push_back(internal::round_decimals(boundary(robot, k, program.waypoints[i].q[k]), kDecimals));
    points.push_back({{"t_s", internal::round_decimals(t[i], kDecimals)}, {"joints", q}});
  }
  j["points"] = std::move(points);
  ordered_json events = ordered_json::array();
  for (const GripperEvent& e : program.events)
    events.push_back({{"t_s", internal::round_decimals(t[e.waypoint], kDecimals)},
                      {"waypoint", e.waypoint},
                      {"action", e.action == GripperAction::Close ? "close" : "open"},
                      {"object", e.object.empty() ? ordered_json() : ordered_json(e.object)}});
  j["events"] = std::move(events);
  return internal::layout_document(j);
}

namespace {

// The frame URScript's poses are in: the link "base" (a UR controller's base
// frame in ROS-Industrial's URDFs), else the root link.
Isometry3d X_WBase(const RobotModel& robot) {
  const int base = robot.find("base");
  if (base < 0)
    return Isometry3d::Identity();
  Isometry3d X = Isometry3d::Identity();
  for (int k = base; k >= 0; k = robot.components[k].parent) {
    if (robot.components[k].joint != JointType::Fixed)
      return Isometry3d::Identity();  // "base" moves: not a base frame
    X = robot.components[k].X_PL0 * X;
  }
  return X;
}

std::string ur_pose(const Isometry3d& X) {
  const Eigen::AngleAxisd aa(X.linear());
  const Vector3d rv = aa.angle() * aa.axis();
  const Vector3d p = X.translation();
  return "p[" + number(p.x()) + ", " + number(p.y()) + ", " + number(p.z()) + ", " +
         number(rv.x()) + ", " + number(rv.y()) + ", " + number(rv.z()) + "]";
}

// The speed a move was taught at: its change over its taught time, clamped;
// `untimed` when it has no taught time.
double taught_speed(double change, double dt, double lo, double hi, double untimed) {
  if (!(dt > 0))
    return std::min(untimed, hi);
  return std::clamp(change / dt, lo, hi);
}

std::string ur_move(const RobotModel& robot, const Waypoint& from, const Waypoint& to,
                    const Isometry3d& X_BaseW) {
  const double dt = to.t - from.t;
  if (to.motion == Motion::Straight) {
    const double path = (to.pose.p_WT - from.pose.p_WT).norm();
    const Isometry3d X_WL = make_pose(to.pose.p_WT, to.pose.quaternion.toRotationMatrix()) *
                            robot.X_FT().inverse();
    return "  movel(" + ur_pose(X_BaseW * X_WL) + ", a=" + number(kUrToolAcceleration, 2) +
           ", v=" + number(taught_speed(path, dt, kMinToolSpeed, kMaxToolSpeed, kUrDefaultToolSpeed)) + ")\n";
  }
  double change = 0, top = INFINITY;
  std::string q = "[";
  for (int j = 0; j < robot.dof(); ++j) {
    change = std::max(change, std::abs(to.q[j] - from.q[j]));
    top = std::min(top, robot.joint_speed[j]);
    q += (j ? ", " : "") + number(to.q[j]);
  }
  return "  movej(" + q + "], a=" + number(kUrJointAcceleration, 2) +
         ", v=" + number(taught_speed(change, dt, kMinJointSpeed, top, kUrDefaultJointSpeed)) + ")\n";
}

const char* kUrHooks =
    "  # Gripper hooks: replace each body with your gripper's commands (for\n"
    "  # example set_tool_digital_out(0, True) and a wait for its input).\n"
    "  def vdt_gripper_close(start_time):\n"
    "    textmsg(\"vdt: close the gripper\")\n"
    "    sleep(start_time)\n"
    "  end\n"
    "  def vdt_gripper_open():\n"
    "    textmsg(\"vdt: open the gripper\")\n"
    "    sleep(%GO%)\n"
    "  end\n";

}  // namespace

std::string export_urscript(const Program& program, const RobotModel& robot) {
  const bool six_revolute =
      robot.dof() == 6 && std::none_of(robot.joint_prismatic.begin(), robot.joint_prismatic.end(),
                                       [](bool p) { return p; });
  if (!six_revolute)
    throw InputError({program.robot_urdf, 0, "format"},
                     "URScript is for an arm of six revolute joints; " + robot.name + " has " +
                         std::to_string(robot.dof()) + " joints (export csv or json instead)");
  std::string hooks = kUrHooks;
  hooks.replace(hooks.find("%GO%"), 4, number(robot.go_time, 3));
  std::string out = "# vdt: " + program.source + "\n# robot " + robot.name + " (" +
                    program.robot_urdf + "), tool link " + program.tool_link + "\n";
  out += "def vdt_program():\n" + hooks;
  const Isometry3d X_BaseW = X_WBase(robot).inverse();
  for (size_t i = 0; i < program.waypoints.size(); ++i) {
    const Waypoint& w = program.waypoints[i];
    out += ur_move(robot, i == 0 ? w : program.waypoints[i - 1], w, X_BaseW);
    for (const GripperEvent& e : program.events) {
      if (e.waypoint != static_cast<int>(i))
        continue;
      out += e.action == GripperAction::Close
                 ? "  vdt_gripper_close(" + number(e.grip.start_time, 3) + ")\n"
                 : std::string("  vdt_gripper_open()\n");
    }
  }
  out += "end\nvdt_program()\n";
  return out;
}

}  // namespace vdt
