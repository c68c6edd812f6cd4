#include "vdt/program/program_json.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "vdt/core/units.hpp"
#include "vdt/robot/arm_model.hpp"

namespace vdt::internal {

namespace {

const char* motion_name(Motion m) {
  return m == Motion::Straight ? "straight" : "joint";
}

std::string format_mm(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", m_to_mm(m));
  return buf;
}

std::string format_deg(double rad) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", rad_to_deg(rad));
  return buf;
}

// A held / object name: a string, or null for none. An empty string is
// refused so that there is one way to write "none".
std::string optional_name(const JsonReader& r, const std::string& key) {
  const Json& v = r.raw(key);
  if (v.is_null())
    return {};
  if (!v.is_string())
    r.fail(key, "expected a name or null, got " + describe_json(v));
  std::string s = v.get<std::string>();
  if (s.empty())
    r.fail(key, "empty name: write null for none");
  return s;
}

}  // namespace

void convert_v1_joints(Joints& q) {
  q[0] = q[0] == 0 ? 0.0 : -q[0];
}

double round_decimals(double value, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(value * scale) / scale + 0.0;  // + 0.0 turns -0 into 0
}

void append_number(std::string& out, double value, int decimals) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, round_decimals(value, decimals));
  out.append(buf, res.ptr);
}

void append_json_string(std::string& out, std::string_view text) {
  static const char* kHex = "0123456789abcdef";
  out.push_back('"');
  for (const char c : text) {
    switch (c) {
      case '"':
        out.append("\\\"");
        break;
      case '\\':
        out.append("\\\\");
        break;
      case '\n':
        out.append("\\n");
        break;
      case '\r':
        out.append("\\r");
        break;
      case '\t':
        out.append("\\t");
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          out.append("\\u00");
          out.push_back(kHex[(c >> 4) & 0xf]);
          out.push_back(kHex[c & 0xf]);
        } else {
          out.push_back(c);
        }
    }
  }
  out.push_back('"');
}

void append_waypoint_json(std::string& out, const Waypoint& w, const std::vector<bool>& prismatic) {
  out.append("{\"t\":");
  append_number(out, w.t, kTimeDecimals);
  out.append(",\"joints\":[");
  for (size_t j = 0; j < w.q.size(); ++j) {
    if (j)
      out.push_back(',');
    if (j < prismatic.size() && prismatic[j])
      append_number(out, m_to_mm(w.q[j]), kLengthDecimals);
    else
      append_number(out, rad_to_deg(w.q[j]), kAngleDecimals);
  }
  out.append("],\"tcp\":{\"position\":[");
  for (int k = 0; k < 3; ++k) {
    if (k)
      out.push_back(',');
    append_number(out, m_to_mm(w.pose.p_WT[k]), kLengthDecimals);
  }
  out.append("],\"quaternion\":[");
  const Quaterniond& u = w.pose.quaternion;
  const double sign = u.w() < 0 ? -1 : 1;  // one of q and -q: w >= 0
  const double wxyz[4] = {sign * u.w(), sign * u.x(), sign * u.y(), sign * u.z()};
  for (int k = 0; k < 4; ++k) {
    if (k)
      out.push_back(',');
    append_number(out, wxyz[k], kQuaternionDecimals);
  }
  out.append("],\"pitch\":");
  append_number(out, rad_to_deg(w.pose.pitch), kAngleDecimals);
  out.append(",\"roll\":");
  append_number(out, rad_to_deg(w.pose.roll), kAngleDecimals);
  out.append("},\"opening\":");
  append_number(out, m_to_mm(w.opening), kLengthDecimals);
  out.append(",\"held\":");
  if (w.held.empty())
    out.append("null");
  else
    append_json_string(out, w.held);
  out.append(",\"motion\":\"");
  out.append(motion_name(w.motion));
  out.append("\"}");
}

void append_event_json(std::string& out, const GripperEvent& e) {
  out.append("{\"t\":");
  append_number(out, e.t, kTimeDecimals);
  out.append(",\"waypoint\":");
  out.append(std::to_string(e.waypoint));
  out.append(e.action == GripperAction::Close ? ",\"action\":\"close\"" : ",\"action\":\"open\"");
  out.append(",\"object\":");
  if (e.object.empty())
    out.append("null");
  else
    append_json_string(out, e.object);
  if (e.action == GripperAction::Close) {
    out.append(",\"grip\":{\"start\":");
    out.append(std::to_string(e.grip.start_level));
    out.append(",\"retain\":");
    out.append(std::to_string(e.grip.retain_level));
    out.append(",\"time\":");
    append_number(out, e.grip.start_time, kTimeDecimals);
    out.push_back('}');
  }
  out.push_back('}');
}

GripForce parse_grip_force(const JsonReader& r) {
  GripForce g;
  const auto level = [&](const char* key) {
    const int v = r.integer(key);
    if (v < 0 || v > kMaxGripLevel)
      r.fail(key, "force level " + std::to_string(v) + " outside 0..15");
    return v;
  };
  g.start_level = level("start");
  g.retain_level = level("retain");
  g.start_time = r.number_in("time", 0, kMaxGripStartTime);
  r.finish();
  return g;
}

Waypoint parse_waypoint(const Json& value, const InputLocation& where) {
  const JsonReader r(value, where);
  Waypoint w;
  w.t = r.number("t");
  // As written (deg, or mm for a prismatic joint): finish_waypoint converts
  // them once the robot is known.
  const Json& joints = r.raw("joints");
  if (!joints.is_array() || joints.empty() || joints.size() > size_t(kMaxArmJoints))
    r.fail("joints", "expected 1 to " + std::to_string(kMaxArmJoints) + " joint values, got " +
                         describe_json(joints));
  const auto values = r.numbers("joints", joints.size());
  w.q = Joints(static_cast<int>(values.size()));
  std::copy(values.begin(), values.end(), w.q.begin());
  const JsonReader tcp = r.object("tcp");
  w.pose.p_WT = tcp.vec3("position") / kMmPerM;
  w.pose.quaternion.coeffs().setConstant(std::nan(""));  // absent: from the joints (finish_waypoint)
  if (tcp.has("quaternion")) {
    const auto u = tcp.numbers("quaternion", 4);
    const Quaterniond read(u[0], u[1], u[2], u[3]);
    if (std::abs(read.norm() - 1) > kQuaternionNormTolerance)
      tcp.fail("quaternion", "not a unit quaternion (norm " + std::to_string(read.norm()) + ")");
    // Kept as read, as the position is: normalising it would move its last
    // written decimal, and save -> load -> save would no longer be identical.
    w.pose.quaternion = read;
  }
  w.pose.pitch = deg_to_rad(tcp.number("pitch"));
  w.pose.roll = deg_to_rad(tcp.number("roll"));
  tcp.finish();
  w.opening = mm_to_m(r.number("opening"));
  if (w.opening < 0)
    r.fail("opening", "negative opening " + describe_json(r.raw("opening")) + " mm");
  w.held = optional_name(r, "held");
  w.motion =
      r.choice("motion", {"joint", "straight"}) == "straight" ? Motion::Straight : Motion::Joint;
  r.finish();
  return w;
}

GripperEvent parse_event(const Json& value, const InputLocation& where) {
  const JsonReader r(value, where);
  GripperEvent e;
  e.t = r.number("t");
  e.waypoint = r.integer("waypoint");
  e.action =
      r.choice("action", {"close", "open"}) == "open" ? GripperAction::Open : GripperAction::Close;
  e.object = optional_name(r, "object");
  // GP's force of a close (version 3); absent, the unit's power-on GP 10, 6, 3,
  // which is what every close of a version-1 or -2 file had.
  if (r.has("grip")) {
    if (e.action != GripperAction::Close)
      r.fail("grip", "only a close event has a grip force");
    e.grip = parse_grip_force(r.object("grip"));
  }
  r.finish();
  return e;
}

void finish_waypoint(Waypoint& w, int version, const RobotModel& model,
                     const InputLocation& where) {
  if (static_cast<int>(w.q.size()) != model.dof()) {
    InputLocation at = where;
    at.field = (where.field.empty() ? "" : where.field + ".") + "joints";
    throw InputError(at, std::to_string(w.q.size()) + " joint values, but " + model.name +
                             " has " + std::to_string(model.dof()));
  }
  for (int j = 0; j < model.dof(); ++j)
    w.q[j] = model.joint_prismatic[j] ? mm_to_m(w.q[j]) : deg_to_rad(w.q[j]);
  if (version == 1)
    convert_v1_joints(w.q);
  // Before version 4 no quaternion was written: it is the joints' (converted on read).
  if (std::isnan(w.pose.quaternion.w()))
    w.pose.quaternion = tool_pose5(model, w.q).quaternion;
  check_waypoint_tcp(w, model, where);
}

void check_waypoint_tcp(const Waypoint& w, const RobotModel& model, const InputLocation& where) {
  const Pose5 fk = tool_pose5(model, w.q);
  InputLocation at = where;
  const std::string base = where.field.empty() ? "" : where.field + ".";
  if (!(fk.quaternion.angularDistance(w.pose.quaternion) <= kTcpAngleTolerance)) {
    at.field = base + "tcp.quaternion";
    throw InputError(at, "differs by " + format_deg(fk.quaternion.angularDistance(w.pose.quaternion)) +
                             " deg from the forward kinematics of its joints");
  }
  // Position: within kTcpTolerance of the FK of the joints.
  const double dist = (fk.p_WT - w.pose.p_WT).norm();
  if (!(dist <= kTcpTolerance)) {
    at.field = base + "tcp.position";
    throw InputError(at, "[" + format_mm(w.pose.p_WT.x()) + ", " + format_mm(w.pose.p_WT.y()) +
                             ", " + format_mm(w.pose.p_WT.z()) + "] mm is " + format_mm(dist) +
                             " mm from the forward kinematics of its joints [" +
                             format_mm(fk.p_WT.x()) + ", " + format_mm(fk.p_WT.y()) + ", " +
                             format_mm(fk.p_WT.z()) + "] (allowed 0.01 mm)");
  }
  // Pitch and roll: J2 + J3 + J4 and J5, compared modulo a turn.
  const struct {
    const char* name;
    double file, fk;
    const char* formula;
  } angles[] = {{"pitch", w.pose.pitch, fk.pitch, "J2+J3+J4"},
                {"roll", w.pose.roll, fk.roll, "J5"}};
  for (const auto& a : angles) {
    if (!(std::abs(wrap_angle(a.file - a.fk)) <= kTcpAngleTolerance)) {
      at.field = base + "tcp." + a.name;
      throw InputError(at, format_deg(a.file) + " deg differs from " + a.formula + " = " +
                               format_deg(a.fk) + " deg of its joints");
    }
  }
}

std::string layout_document(const nlohmann::ordered_json& j) {
  std::string out = "{\n";
  bool first = true;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!first)
      out.append(",\n");
    first = false;
    out.append("  ");
    out.append(nlohmann::ordered_json(it.key()).dump());
    out.append(": ");
    if (it.value().is_array() && !it.value().empty()) {
      // One element per line.
      out.append("[\n");
      for (size_t i = 0; i < it.value().size(); ++i) {
        out.append("    ");
        out.append(it.value()[i].dump());
        out.append(i + 1 < it.value().size() ? ",\n" : "\n");
      }
      out.append("  ]");
    } else {
      out.append(it.value().dump());
    }
  }
  out.append("\n}\n");
  return out;
}

std::string units_json() {
  return R"({"length":"mm","angle":"deg","time":"s"})";
}

void check_program_units(const JsonReader& header) {
  const JsonReader units = header.object("units");
  const struct {
    const char* key;
    const char* unit;
  } expected[] = {{"length", "mm"}, {"angle", "deg"}, {"time", "s"}};
  for (const auto& e : expected) {
    const std::string u = units.string(e.key);
    if (u != e.unit)
      units.fail(e.key, "unsupported unit \"" + u + "\", expected \"" + e.unit + "\"");
  }
  units.finish();
}

void parse_robot_header(const JsonReader& header, Program& program) {
  const JsonReader robot = header.object("robot");
  program.robot_name = robot.string("name");
  if (program.robot_name.empty())
    robot.fail("name", "empty robot name");
  program.robot_hash = robot.string("hash");
  // Any arm (version 4): its URDF by absolute path, and its tool link; its
  // tool length (T from the tool link) may be 0.
  program.robot_urdf = robot.string_or("urdf", "");
  program.tool_link = robot.string_or("tool_link", "");
  program.tool_length = mm_to_m(program.robot_urdf.empty() ? robot.positive("tool_length")
                                                           : robot.number_in("tool_length", 0, 1e3));
  robot.finish();
}

void parse_scene(const JsonReader& header, Program& program) {
  const Json& scene = header.raw("scene");
  if (!scene.is_null() && !scene.is_object())
    header.fail("scene", "expected the embedded scene object or null, got " + describe_json(scene));
  program.scene = scene;
}

RobotModel load_program_robot(const Program& program, const InputLocation& where) {
  try {
    if (!program.robot_urdf.empty())
      return load_arm_model(program.robot_urdf, UrdfOptions{program.tool_link, {}});
    return load_bundled_robot_model(program.robot_name, program.tool_length);
  } catch (const InputError& e) {
    InputLocation at = where;
    at.field = "robot.name";
    if (e.where().file.empty())
      throw InputError(at, e.reason());
    throw InputError(at,
                     "cannot load robot description \"" + program.robot_name + "\": " + e.what());
  }
}

void set_program_arm_timing(Program& program, const RobotModel& model) {
  if (model.closed_form())
    return;
  program.joint_prismatic = model.joint_prismatic;
  program.joint_speed = model.joint_speed;
  program.open_time = model.go_time;
}

}  // namespace vdt::internal
