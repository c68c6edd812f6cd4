#include "vdt/movemaster/export.hpp"

#include <algorithm>
#include <cassert>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

#include "vdt/core/error.hpp"
#include "vdt/core/hash.hpp"
#include "vdt/core/units.hpp"
#include "vdt/movemaster/movemaster.hpp"
#include "vdt/program/program_json.hpp"
#include "vdt/program/refine.hpp"
#include "vdt/program/trajectory_export.hpp"

namespace vdt {

namespace {

/// MS: one intermediate point per started kStraightStep of travel [m], within [1,
/// kMaxStraightPoints].
constexpr double kStraightStep = 0.010;
constexpr int kMaxStraightPoints = 99;
/// Decimals of the CSV and JSON exports (mm, deg, s).
constexpr int kTableDecimals = 6;
/// Opening [m] at or below which the fingers count as closed.
constexpr double kClosedOpening = 1e-6;

double round_tenth(double value) {
  return round_to_tenth(value);
}

/// A number with fixed decimals, no "-0".
std::string fixed(double value, int decimals = kTableDecimals) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, internal::round_decimals(value, decimals),
                                 std::chars_format::fixed, decimals);
  return std::string(buf, res.ptr);
}

const char* motion_name(Motion m) {
  return m == Motion::Straight ? "straight" : "joint";
}
const char* action_name(GripperAction a) {
  return a == GripperAction::Open ? "open" : "close";
}

/// Whether the hand is closed as the arm arrives at each waypoint: the state
/// after the last event at an earlier waypoint. Before the first event it is
/// the opposite of that event's action; with no events at all it is closed
/// when the first waypoint holds something or its fingers are shut.
std::vector<char> hand_closed_on_arrival(const Program& p) {
  std::vector<char> closed(p.waypoints.size(), 0);
  bool state;
  if (!p.events.empty())
    state = p.events.front().action == GripperAction::Open;
  else
    state = !p.waypoints.empty() &&
            (!p.waypoints.front().held.empty() || p.waypoints.front().opening <= kClosedOpening);
  size_t k = 0;
  for (size_t i = 0; i < p.waypoints.size(); ++i) {
    while (k < p.events.size() && p.events[k].waypoint < static_cast<int>(i))
      state = p.events[k++].action == GripperAction::Close;
    closed[i] = state;
  }
  return closed;
}

/// The drive-unit pose of a waypoint, in mm and degrees rounded to 0.1.
struct UnitPose {
  double v[5];  ///< x, y, z [mm], pitch, roll [deg]
};

UnitPose unit_pose(const Waypoint& w) {
  return {{round_tenth(m_to_mm(w.pose.p_WT.x())), round_tenth(m_to_mm(w.pose.p_WT.y())),
           round_tenth(m_to_mm(w.pose.p_WT.z())), round_tenth(rad_to_deg(w.pose.pitch)),
           round_tenth(rad_to_deg(w.pose.roll))}};
}

/// Largest TI count (0.1 s units).
constexpr int kMaxTimer = 32767;
/// Steps between stored-program line numbers, tried in turn: 10 (room to
/// insert lines by hand) when the program fits, else finer down to 1.
constexpr int kLineSteps[] = {10, 5, 2, 1};

std::string pd_line(int n, const UnitPose& u) {
  std::string s = "PD " + std::to_string(n);
  for (double v : u.v)
    s += ", " + unit_number(v);
  return s;
}

bool same_pose(const UnitPose& a, const UnitPose& b) {
  for (int k = 0; k < 5; ++k)
    if (a.v[k] != b.v[k])
      return false;
  return true;
}

// The rounded pose of every waypoint, each checked reachable; an empty
// vector and `fail` set for the first that is not.
std::vector<UnitPose> reachable_poses(const Program& p, const RobotModel& model,
                                      ExportResult& fail) {
  const int n = static_cast<int>(p.waypoints.size());
  std::vector<UnitPose> poses(n);
  for (int i = 0; i < n; ++i) {
    poses[i] = unit_pose(p.waypoints[i]);
    const UnitPose& u = poses[i];
    Pose5 target;
    target.p_WT = Vector3d(mm_to_m(u.v[0]), mm_to_m(u.v[1]), mm_to_m(u.v[2]));
    target.pitch = deg_to_rad(u.v[3]);
    target.roll = deg_to_rad(u.v[4]);
    const IkResult ik = solve_ik(model, target, p.waypoints[i].q);
    if (!ik.ok()) {
      fail.failed_waypoint = i;
      fail.failure = "waypoint " + std::to_string(i) +
                     " rounded to 0.1 mm / 0.1 deg is out of reach: " + ik.message(model);
      return {};
    }
  }
  return poses;
}

// The unit's pose at the origin OG goes to (all joints 0).
UnitPose origin_pose(const RobotModel& model) {
  Waypoint origin;
  origin.pose = tool_pose5(model, Joints{});
  return unit_pose(origin);
}

// Whether each waypoint needs a motion: not when the arm is already at its
// rounded pose (the origin after OG, or the previous waypoint's).
std::vector<char> waypoints_that_move(const RobotModel& model, const std::vector<UnitPose>& poses) {
  std::vector<char> moves(poses.size(), 0);
  UnitPose at = origin_pose(model);
  for (size_t i = 0; i < poses.size(); ++i) {
    moves[i] = !same_pose(poses[i], at);
    at = poses[i];
  }
  return moves;
}

// Position numbers: one per distinct rounded pose of a waypoint that moves,
// in order of first use (0 for one that does not move and has no position);
// `table` receives the distinct poses.
std::vector<int> number_positions(const std::vector<UnitPose>& poses,
                                  const std::vector<char>& moves, std::vector<UnitPose>& table) {
  std::vector<int> number(poses.size(), 0);
  for (size_t i = 0; i < poses.size(); ++i) {
    for (size_t k = 0; k < table.size() && number[i] == 0; ++k)
      if (same_pose(table[k], poses[i]))
        number[i] = static_cast<int>(k) + 1;
    if (number[i] == 0 && moves[i]) {
      table.push_back(poses[i]);
      number[i] = static_cast<int>(table.size());
    }
  }
  return number;
}

// GP's line for the force of events[event]; its time must be whole tenths
// of a second, as GP counts it.
std::string gp_line(const GripForce& g, int event) {
  const long tenths = std::lround(g.start_time * 10);
  if (std::abs(g.start_time * 10 - static_cast<double>(tenths)) > 1e-6)
    throw InputError({"", 0, "events[" + std::to_string(event) + "].grip.time"},
                     "grip time " + fixed(g.start_time, 3) +
                         " s is not a multiple of 0.1 s, which GP cannot express");
  return "GP " + std::to_string(g.start_level) + ", " + std::to_string(g.retain_level) + ", " +
         std::to_string(tenths);
}

// GC or GO of events[k] and its TI. GP comes before the first GC and before
// each GC whose force differs from the last GP written (`gp`), so the unit
// closes as the program recorded whatever an earlier program left set.
void write_event(const Program& p, size_t k, int dwell, std::optional<GripForce>& gp,
                 std::vector<std::string>& lines) {
  const GripperEvent& e = p.events[k];
  if (e.action == GripperAction::Close && gp != e.grip) {
    lines.push_back(gp_line(e.grip, static_cast<int>(k)));
    gp = e.grip;
  }
  lines.push_back(e.action == GripperAction::Close ? "GC" : "GO");
  if (dwell > 0)
    lines.push_back("TI " + std::to_string(dwell));
}

// OUT.meta.json: where each position came from.
// `text` is the program it describes: its SHA-256 pairs the two files
// (a meta beside another program is stale, workflow::read_export_meta).
std::string movemaster_meta(const Program& p, const ExportOptions& o, const std::string& text,
                            const std::vector<int>& number, size_t positions_used, int dwell) {
  nlohmann::ordered_json meta;
  meta["format"] = "vdt-movemaster-meta";
  // Version 3 added "scene" (vdt send verifies in it), "program_sha256" and "edits".
  meta["version"] = kMovemasterMetaVersion;
  meta["program_sha256"] = sha256_hex(text);
  meta["source"] = p.source;
  meta["scene"] = nlohmann::ordered_json::parse(p.scene.dump());
  meta["robot"] = {{"name", p.robot_name},
                   {"hash", p.robot_hash},
                   {"tool_length_mm", round_tenth(m_to_mm(p.tool_length))}};
  meta["points"] = p.waypoints.size();
  meta["positions_used"] = positions_used;
  meta["speed"] = o.speed;
  meta["grip_dwell_s"] = dwell / 10.0;
  meta["stored"] = o.stored;
  meta["line_ending"] = o.crlf ? "CRLF" : "LF";
  nlohmann::ordered_json positions = nlohmann::ordered_json::array();
  for (size_t i = 0; i < number.size(); ++i)
    positions.push_back({{"position", number[i]}, {"waypoint", i}});
  meta["positions"] = std::move(positions);
  // Version 3: the edits made since teaching, oldest first.
  nlohmann::ordered_json edits = nlohmann::ordered_json::array();
  for (const ExportEdit& e : o.edits)
    edits.push_back({{"kind", e.kind},
                     {"waypoint", e.waypoint},
                     {"t", std::round(e.t * 1e3) / 1e3},
                     {"description", e.description}});
  meta["edits"] = std::move(edits);
  return internal::layout_document(meta);
}

// What a MOVEMASTER export holds before it is written: the positions and
// the program's lines from SP on (motions, gripper events, timers).
struct MovemasterPlan {
  std::vector<UnitPose> table;       ///< distinct positions, PD 1..
  std::vector<int> number;           ///< each waypoint's position (0: none)
  std::vector<std::string> program;  ///< the lines from SP on, without ED
};

// The plan of `p`, or an empty plan with `r`'s failure set for the first
// waypoint out of reach.
MovemasterPlan plan_movemaster(const Program& p, const RobotModel& model, const ExportOptions& o,
                               int dwell, ExportResult& r) {
  MovemasterPlan plan;
  const std::vector<UnitPose> poses = reachable_poses(p, model, r);
  if (!r.ok())
    return plan;
  const std::vector<char> moves = waypoints_that_move(model, poses);
  plan.number = number_positions(poses, moves, plan.table);
  plan.program.push_back("SP " + std::to_string(o.speed));
  plan.program.push_back("OG");
  // Motions in order, with the gripper events after the waypoint they belong
  // to. OG brings the arm to the origin; a waypoint at the pose the arm is
  // already at gets no motion.
  UnitPose at = origin_pose(model);
  const std::vector<char> closed = hand_closed_on_arrival(p);
  std::optional<GripForce> gp;  // the last GP written
  size_t k = 0;
  for (size_t i = 0; i < p.waypoints.size(); ++i) {
    if (moves[i]) {
      const std::string flag = closed[i] ? ", C" : ", O";
      const std::string num = std::to_string(plan.number[i]);
      if (i > 0 && p.waypoints[i].motion == Motion::Straight) {
        const Vector3d a(at.v[0], at.v[1], at.v[2]);
        const Vector3d b(poses[i].v[0], poses[i].v[1], poses[i].v[2]);
        const double travel = mm_to_m((b - a).norm());
        const int points = std::clamp(static_cast<int>(std::ceil(travel / kStraightStep - 1e-9)), 1,
                                      kMaxStraightPoints);
        plan.program.push_back("MS " + num + ", " + std::to_string(points) + flag);
      } else {
        plan.program.push_back("MO " + num + flag);
      }
      at = poses[i];
    }
    for (; k < p.events.size() && p.events[k].waypoint == static_cast<int>(i); ++k)
      write_event(p, k, dwell, gp, plan.program);
  }
  return plan;
}

// Lines of the unit's memory the plan takes as a stored program (with its ED).
size_t stored_lines(const MovemasterPlan& plan) {
  return plan.program.size() + 1;
}

// Whether the plan fits the unit: its positions, and as a stored program its lines.
bool fits_unit(const MovemasterPlan& plan, bool stored) {
  return static_cast<int>(plan.table.size()) <= kMaxDrivePositions &&
         (!stored || static_cast<int>(stored_lines(plan)) <= kMaxStoredLines);
}

// The first refinement tolerance (mm and deg alike, from a fixed ladder)
// after which the program fits the unit, as "--tolerance-mm T
// --tolerance-deg T (N positions, M lines)", or a sentence saying none does.
std::string fitting_refinement(const Program& p, const RobotModel& model, const ExportOptions& o,
                               int dwell) {
  // Tolerances tried [mm, deg]: a ladder from vdt refine's default upwards.
  constexpr double kLadder[] = {1, 2, 3, 5, 10, 20};
  for (const double t : kLadder) {
    RefineOptions ro;
    ro.tolerance_m = mm_to_m(t);
    ro.tolerance_rad = deg_to_rad(t);
    const RefineResult refined = refine_program(p, ro, joint_range_check(model));
    ExportResult ignored;
    const MovemasterPlan plan = plan_movemaster(refined.program, model, o, dwell, ignored);
    if (ignored.ok() && fits_unit(plan, o.stored))
      return "vdt refine PROGRAM -o OUT --tolerance-mm " + unit_number(t) + " --tolerance-deg " +
             unit_number(t) + " would make it fit (" + std::to_string(plan.table.size()) +
             " positions, " + std::to_string(stored_lines(plan)) +
             " stored lines; verification may keep a few more points)";
  }
  return "no refinement up to 20 mm / 20 deg makes it fit; split the program";
}

ExportResult export_movemaster(const Program& p, const RobotModel& model, const ExportOptions& o) {
  ExportResult r;
  const double tool_mm = m_to_mm(p.tool_length);
  if (std::abs(tool_mm - round_tenth(tool_mm)) > 1e-6)
    throw InputError({"", 0, "robot.tool_length"},
                     "tool length " + fixed(tool_mm) +
                         " mm is not a multiple of 0.1 mm, which TL cannot express");
  const int dwell = static_cast<int>(std::lround(o.grip_dwell * 10));
  if (!(o.grip_dwell >= 0) || dwell > kMaxTimer)
    throw InputError({"", 0, "grip_dwell"},
                     "grip dwell " + fixed(o.grip_dwell, 1) + " s outside 0..3276.7");
  const MovemasterPlan plan = plan_movemaster(p, model, o, dwell, r);
  if (!r.ok())
    return r;
  // The unit's memory: 629 positions, and 2048 lines for a stored program.
  if (!fits_unit(plan, o.stored))
    throw InputError(
        {"", 0, "waypoints"},
        "the program needs " + std::to_string(plan.table.size()) + " positions" +
            (o.stored ? " and " + std::to_string(stored_lines(plan)) + " stored lines"
                      : std::string()) +
            " but the drive unit holds at most " + std::to_string(kMaxDrivePositions) +
            " positions" +
            (o.stored ? " and " + std::to_string(kMaxStoredLines) + " lines" : std::string()) +
            "; " + fitting_refinement(p, model, o, dwell));

  // Direct mode: nest, tool, positions; the motions directly or as a stored
  // program numbered with the widest step that stays within the unit's lines.
  const std::string eol = o.crlf ? "\r\n" : "\n";
  r.text += "NT" + eol + "TL " + unit_number(tool_mm) + eol;
  for (size_t k = 0; k < plan.table.size(); ++k)
    r.text += pd_line(static_cast<int>(k) + 1, plan.table[k]) + eol;
  if (o.stored) {
    const size_t lines = stored_lines(plan);
    const int step = *std::find_if(std::begin(kLineSteps), std::end(kLineSteps), [&](int s) {
      return static_cast<int>(lines) * s <= kMaxStoredLines;
    });
    int label = 0;
    for (const std::string& line : plan.program)
      r.text += std::to_string(label += step) + " " + line + eol;
    r.text += std::to_string(label + step) + " ED" + eol + "RN" + eol;
  } else {
    for (const std::string& line : plan.program)
      r.text += line + eol;
  }
  r.meta = movemaster_meta(p, o, r.text, plan.number, plan.table.size(), dwell);
  return r;
}

/// A CSV field, quoted when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos)
    return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"')
      q += '"';
    q += c;
  }
  return q + "\"";
}

ExportResult export_csv(const Program& p) {
  ExportResult r;
  std::string& t = r.text;
  t += "index,t_s,j1_deg,j2_deg,j3_deg,j4_deg,j5_deg,x_mm,y_mm,z_mm,pitch_deg,roll_deg,"
       "opening_mm,held,motion,event\n";
  // Appends ",value". (Not t += "," + value: on "literal" + a temporary
  // string GCC 12 warns falsely at -O3, -Wrestrict, bug 105329.)
  const auto field = [&t](const std::string& value) {
    t += ',';
    t += value;
  };
  size_t k = 0;
  for (size_t i = 0; i < p.waypoints.size(); ++i) {
    const Waypoint& w = p.waypoints[i];
    t += std::to_string(i);
    field(fixed(w.t));
    for (double q : w.q)
      field(fixed(rad_to_deg(q)));
    for (int c = 0; c < 3; ++c)
      field(fixed(m_to_mm(w.pose.p_WT[c])));
    field(fixed(rad_to_deg(w.pose.pitch)));
    field(fixed(rad_to_deg(w.pose.roll)));
    field(fixed(m_to_mm(w.opening)));
    field(csv_field(w.held));
    field(motion_name(w.motion));
    // Events at this waypoint: "close" or "close:object", several joined by ';'.
    std::string events;
    for (; k < p.events.size() && p.events[k].waypoint == static_cast<int>(i); ++k) {
      if (!events.empty())
        events += ";";
      events += action_name(p.events[k].action);
      if (!p.events[k].object.empty())
        events += ":" + p.events[k].object;
    }
    field(csv_field(events));
    t += '\n';
  }
  return r;
}

ExportResult export_json(const Program& p) {
  using nlohmann::ordered_json;
  const auto num = [](double v) { return internal::round_decimals(v, kTableDecimals); };
  const auto name = [](const std::string& s) {
    return s.empty() ? ordered_json() : ordered_json(s);
  };
  ordered_json j;
  j["format"] = "vdt-export";
  j["version"] = 1;
  j["units"] = {{"length", "mm"}, {"angle", "deg"}, {"time", "s"}};
  j["robot"] = {
      {"name", p.robot_name}, {"hash", p.robot_hash}, {"tool_length", num(m_to_mm(p.tool_length))}};
  j["source"] = p.source;
  ordered_json waypoints = ordered_json::array();
  for (size_t i = 0; i < p.waypoints.size(); ++i) {
    const Waypoint& w = p.waypoints[i];
    ordered_json joints = ordered_json::array();
    for (double q : w.q)
      joints.push_back(num(rad_to_deg(q)));
    waypoints.push_back({{"index", i},
                         {"t", num(w.t)},
                         {"joints", joints},
                         {"x", num(m_to_mm(w.pose.p_WT.x()))},
                         {"y", num(m_to_mm(w.pose.p_WT.y()))},
                         {"z", num(m_to_mm(w.pose.p_WT.z()))},
                         {"pitch", num(rad_to_deg(w.pose.pitch))},
                         {"roll", num(rad_to_deg(w.pose.roll))},
                         {"opening", num(m_to_mm(w.opening))},
                         {"held", name(w.held)},
                         {"motion", motion_name(w.motion)}});
  }
  j["waypoints"] = std::move(waypoints);
  ordered_json events = ordered_json::array();
  for (const GripperEvent& e : p.events)
    events.push_back({{"t", num(e.t)},
                      {"waypoint", e.waypoint},
                      {"action", action_name(e.action)},
                      {"object", name(e.object)}});
  j["events"] = std::move(events);
  ExportResult r;
  r.text = internal::layout_document(j);
  return r;
}

// Any arm other than the RV-M1: its joint trajectory or URScript.
ExportResult export_any_arm(const Program& program, const RobotModel& model,
                            const ExportOptions& options) {
  ExportResult r;
  switch (options.format) {
    case ExportFormat::Movemaster:
      throw InputError({"", 0, "format"}, "MOVEMASTER is the RV-M1's language; " + model.name +
                                              " exports csv, json or urscript");
    case ExportFormat::Csv:
      r.text = export_joint_csv(program, model, options.speed);
      break;
    case ExportFormat::Json:
      r.text = export_joint_json(program, model, options.speed);
      break;
    case ExportFormat::Urscript:
      r.text = export_urscript(program, model);
      break;
  }
  return r;
}

}  // namespace

ExportResult export_program(const Program& program, const RobotModel& model,
                            const ExportOptions& options) {
  if (options.speed < 0 || options.speed > 9)
    throw InputError({"", 0, "speed"}, "speed " + std::to_string(options.speed) + " outside 0..9");
  if (!model.closed_form())
    return export_any_arm(program, model, options);
  assert(std::abs(model.dims.tool_length - program.tool_length) < 1e-9 &&
         "export_program: the model must carry the program's tool length");
  switch (options.format) {
    case ExportFormat::Movemaster:
      return export_movemaster(program, model, options);
    case ExportFormat::Csv:
      return export_csv(program);
    case ExportFormat::Json:
      return export_json(program);
    case ExportFormat::Urscript:
      throw InputError({"", 0, "format"},
                       "URScript is for Universal Robots arms; export the RV-M1 as movemaster");
  }
  return {};
}

ExportFormat parse_export_format(const std::string& name, const std::string& field) {
  if (name == "movemaster")
    return ExportFormat::Movemaster;
  if (name == "csv")
    return ExportFormat::Csv;
  if (name == "json")
    return ExportFormat::Json;
  if (name == "urscript")
    return ExportFormat::Urscript;
  throw InputError({"", 0, field},
                   "unknown format \"" + name + "\", expected movemaster, csv, json or urscript");
}

}  // namespace vdt
