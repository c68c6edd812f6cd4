// The page's scene and state messages. The state message is written by hand
// with std::to_chars (one per sample, BM_BrowserState); the scene message,
// sent rarely, with nlohmann::json.

#include "vdt/viz/page_messages.hpp"

#include <charconv>
#include <cmath>

#include <nlohmann/json.hpp>

#include "vdt/core/units.hpp"
#include "vdt/viz/program_state.hpp"

namespace vdt::viz {

namespace {

using J = nlohmann::ordered_json;

// Decimals of a length [m] (10 um) and of a quaternion component or colour.
constexpr int kLengthDecimals = 5;
constexpr int kUnitDecimals = 4;
// Decimals of a time [s].
constexpr int kTimeDecimals = 4;

const char* shape_name(render::Shape shape) {
  switch (shape) {
    case render::Shape::kBox:
      return "box";
    case render::Shape::kCylinder:
      return "cylinder";
    case render::Shape::kSphere:
      return "sphere";
  }
  return "box";
}

// `v` with `decimals` digits after the point, trailing zeros dropped.
void append_number(std::string& out, double v, int decimals) {
  char buf[48];
  if (!std::isfinite(v))
    v = 0;  // every drawn value is finite (DrawList's checks); never "nan" in JSON
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  if (ec != std::errc())
    end = buf + std::snprintf(buf, sizeof buf, "%.6g", v);
  char* last = end;
  for (char* p = buf; p < end; ++p)
    if (*p == '.') {
      while (last > p + 1 && last[-1] == '0')
        --last;
      if (last == p + 1)
        --last;
      break;
    }
  if (last - buf == 2 && buf[0] == '-' && buf[1] == '0')
    out.push_back('0');
  else
    out.append(buf, last);
}

void append_numbers(std::string& out, std::initializer_list<double> values, int decimals) {
  bool first = true;
  for (double v : values) {
    if (!first)
      out.push_back(',');
    first = false;
    append_number(out, v, decimals);
  }
}

J rgba_json(const render::Rgba& c) {
  const auto unit = [](float v) { return std::round(double{v} * 1e4) / 1e4; };
  return {unit(c.r), unit(c.g), unit(c.b), unit(c.a)};
}

J vector_json(const Eigen::Vector3d& v) {
  const auto len = [](double x) { return std::round(x * 1e5) / 1e5; };
  return {len(v.x()), len(v.y()), len(v.z())};
}

J range_json(const SolidRange& range) {
  return {range.begin, range.end};
}

bool same_color(const render::Rgba& a, const render::Rgba& b) {
  return a.r == b.r && a.g == b.g && a.b == b.b && a.a == b.a;
}

J camera_json(const render::Camera& camera) {
  return {{"eye", vector_json(camera.eye)},
          {"target", vector_json(camera.target)},
          {"up", vector_json(camera.up)},
          {"fov_y_deg", std::round(rad_to_deg(camera.fov_y) * 1e4) / 1e4},
          {"near", camera.near},
          {"far", camera.far}};
}

J table_json(const std::optional<render::TablePlane>& table) {
  if (!table)
    return nullptr;
  return {{"center_xy", {table->center_xy.x(), table->center_xy.y()}},
          {"size_xy", {table->size_xy.x(), table->size_xy.y()}},
          {"color", rgba_json(table->color)},
          {"grid_color", rgba_json(table->grid_color)},
          {"grid_spacing", table->grid_spacing}};
}

J triangles_json(const std::vector<render::Triangle>& triangles) {
  J positions = J::array(), colors = J::array();
  const auto len = [](double x) { return std::round(x * 1e5) / 1e5; };
  for (const render::Triangle& t : triangles) {
    for (const Eigen::Vector3d* p : {&t.p_WA, &t.p_WB, &t.p_WC})
      for (int i = 0; i < 3; ++i)
        positions.push_back(len((*p)[i]));
    const J c = rgba_json(t.color);
    for (int i = 0; i < 3; ++i)
      colors.push_back(c[i]);
  }
  return {{"positions", positions}, {"colors", colors}};
}

// Each mesh's geometry in its own frame G, once: `vertices` (3 numbers a
// vertex [m]), `triangles` (3 vertex indices a triangle, counter-clockwise
// seen from the front) and its colour. A state gives its pose.
J meshes_json(const std::vector<render::MeshSolid>& meshes) {
  J out = J::array();
  const auto len = [](double x) { return std::round(x * 1e5) / 1e5; };
  for (const render::MeshSolid& m : meshes) {
    J vertices = J::array(), triangles = J::array();
    for (const Eigen::Vector3d& p_GV : m.vertices_G)
      for (int i = 0; i < 3; ++i)
        vertices.push_back(len(p_GV[i]));
    for (const Eigen::Vector3i& t : m.triangles)
      for (int i = 0; i < 3; ++i)
        triangles.push_back(t[i]);
    out.push_back({{"vertices", vertices}, {"triangles", triangles}, {"color", rgba_json(m.color)}});
  }
  return out;
}

// Pose X as x, y, z [m], then the quaternion w, x, y, z.
void append_pose(std::string& out, const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  const Eigen::Vector3d& p = X.translation();
  append_numbers(out, {p.x(), p.y(), p.z()}, kLengthDecimals);
  out.push_back(',');
  append_numbers(out, {q.w(), q.x(), q.y(), q.z()}, kUnitDecimals);
}

// The status strip's fields.
void append_status(std::string& out, const PageStatus& s) {
  out += "\"status\":{\"t\":";
  append_number(out, s.t, kTimeDecimals);
  out += ",\"samples\":" + std::to_string(s.samples);
  out += ",\"waypoints\":" + std::to_string(s.waypoints);
  out += s.recording ? ",\"recording\":true" : ",\"recording\":false";
  out += s.bound ? ",\"bound\":true" : ",\"bound\":false";
  out += ",\"held\":";
  out += s.held.empty() ? "null" : J(s.held).dump();
  out += ",\"gripper\":{\"opening_mm\":";
  append_number(out, m_to_mm(s.opening), 2);
  out += s.closed ? ",\"closed\":true}" : ",\"closed\":false}";
  out += s.rejecting ? ",\"rejecting\":true" : ",\"rejecting\":false";
  out += ",\"refused\":";
  if (s.refused_t < 0) {
    out += "null";
  } else {
    out += "{\"t\":";
    append_number(out, s.refused_t, kTimeDecimals);
    out += ",\"cause\":" + J(s.refused_cause).dump();
    out += ",\"reason\":" + J(s.refused_reason).dump() + "}";
  }
  out += ",\"problems\":" + std::to_string(s.problems) + "}";
}

}  // namespace

PageStatus page_status(const TeachSession& session) {
  const SessionState& state = session.state();
  PageStatus s;
  s.t = state.t;
  s.samples = session.counters().samples;
  s.waypoints = session.counters().waypoints;
  s.bound = state.bound;
  if (state.gripper.held >= 0)
    s.held = session.scene().objects[static_cast<size_t>(state.gripper.held)].name;
  s.opening = state.gripper.opening();
  const auto& events = session.program().events;
  s.closed = !events.empty() && events.back().action == GripperAction::Close;
  s.rejecting = state.last_reject != RejectReason::None;
  const auto& teach_events = session.events();
  for (auto e = teach_events.rbegin(); e != teach_events.rend(); ++e)
    if (e->kind == "rejected") {
      s.refused_t = e->t;
      s.refused_cause = e->cause;
      s.refused_reason = e->reason;
      break;
    }
  s.problems = static_cast<int>(session.problems().size());
  return s;
}

std::string scene_message(const render::DrawList& list, const DrawLayout& layout,
                          const render::Camera& camera) {
  J solids = J::array();
  for (const render::Solid& s : list.solids)
    solids.push_back({{"shape", shape_name(s.shape)},
                      {"size", vector_json(s.size)},
                      {"color", rgba_json(s.color)}});
  const J message = {{"type", "scene"},
                     {"version", kPageMessageVersion},
                     {"units", {{"length", "m"}, {"color", "sRGB"}}},
                     {"camera", camera_json(camera)},
                     {"groups",
                      {{"robot", range_json(layout.robot)},
                       {"objects", range_json(layout.objects)},
                       {"hand", range_json(layout.operator_hand)},
                       {"grasp_zone", range_json(layout.grasp_zone)}}},
                     {"table", table_json(list.table)},
                     {"solids", solids},
                     {"triangles", triangles_json(list.triangles)},
                     {"meshes", meshes_json(list.meshes)}};
  return message.dump();
}

void state_message(const render::DrawList& list, const PageStatus& status, std::string& out) {
  out.clear();
  out += "{\"type\":\"state\",\"version\":" + std::to_string(kPageMessageVersion) + ",";
  // Poses: x, y, z [m], then the quaternion w, x, y, z of each solid.
  out += "\"poses\":[";
  for (size_t i = 0; i < list.solids.size(); ++i) {
    if (i > 0)
      out.push_back(',');
    append_pose(out, list.solids[i].X_WG);
  }
  // The meshes' poses, likewise, in the scene message's order.
  out += "],\"mesh_poses\":[";
  for (size_t i = 0; i < list.meshes.size(); ++i) {
    if (i > 0)
      out.push_back(',');
    append_pose(out, list.meshes[i].X_WG);
  }
  // Outlines: [index, r, g, b] of each outlined solid.
  out += "],\"outlines\":[";
  bool first = true;
  for (size_t i = 0; i < list.solids.size(); ++i) {
    const render::Solid& s = list.solids[i];
    if (!s.outlined())
      continue;
    const render::Rgba c = s.outline.a > 0 ? s.outline : render::Rgba{1, 1, 1, 1};
    out += first ? "[" : ",[";
    first = false;
    out += std::to_string(i) + ",";
    append_numbers(out, {c.r, c.g, c.b}, kUnitDecimals);
    out.push_back(']');
  }
  // Lines: both ends [m], the width [px], the colour.
  out += "],\"lines\":[";
  for (size_t i = 0; i < list.lines.size(); ++i) {
    const render::Line& l = list.lines[i];
    out += i > 0 ? ",[" : "[";
    append_numbers(out, {l.p_WA.x(), l.p_WA.y(), l.p_WA.z(), l.p_WB.x(), l.p_WB.y(), l.p_WB.z()},
                   kLengthDecimals);
    out.push_back(',');
    append_numbers(out, {l.width_px, l.color.r, l.color.g, l.color.b, l.color.a}, kUnitDecimals);
    out.push_back(']');
  }
  out += "],";
  append_status(out, status);
  out.push_back('}');
}

bool same_shapes(const render::DrawList& a, const render::DrawList& b) {
  if (a.solids.size() != b.solids.size() || a.meshes.size() != b.meshes.size() ||
      a.triangles.size() != b.triangles.size() || a.table.has_value() != b.table.has_value())
    return false;
  for (size_t i = 0; i < a.meshes.size(); ++i)
    if (!a.meshes[i].same_geometry(b.meshes[i]) || !same_color(a.meshes[i].color, b.meshes[i].color))
      return false;
  for (size_t i = 0; i < a.solids.size(); ++i) {
    const render::Solid& x = a.solids[i];
    const render::Solid& y = b.solids[i];
    if (x.shape != y.shape || x.size != y.size || !same_color(x.color, y.color))
      return false;
  }
  for (size_t i = 0; i < a.triangles.size(); ++i) {
    const render::Triangle& x = a.triangles[i];
    const render::Triangle& y = b.triangles[i];
    if (x.p_WA != y.p_WA || x.p_WB != y.p_WB || x.p_WC != y.p_WC || !same_color(x.color, y.color))
      return false;
  }
  if (a.table && (a.table->center_xy != b.table->center_xy || a.table->size_xy != b.table->size_xy))
    return false;
  return true;
}

PagePublisher::PagePublisher(hand::PageLink& link, const TeachSession& session, VizOptions options)
    : link_(link), options_(std::move(options)) {
  // Framed as `vdt render` frames the scene: start joints, fingers open, the
  // hand resting on the robot's hand.
  const RobotModel& robot = session.robot();
  StaticState start;
  start.q = session.scene().initial_joints;
  start.finger_travel = {0.5 * robot.max_opening, 0.5 * robot.max_opening};
  RobotFrames frames;
  frames.resize(robot);
  forward_kinematics(robot, start.q, start.finger_travel, frames);
  const hand::HandPose resting = hand_on_robot(robot, frames);
  start.hand = &resting;
  build_draw_list(robot, session.scene(), start, options_, frames, list_);
  camera_ = render::camera_preset(render::CameraView::kIso, list_.bounds(), kPageViewAspect);
}

void PagePublisher::publish(const TeachSession& session, bool recording) {
  const DrawLayout layout = build_draw_list(session, options_, list_);
  if (!scene_sent_ || !same_shapes(list_, shown_)) {
    shown_ = list_;
    link_.set_scene(scene_message(list_, layout, camera_));
    scene_sent_ = true;
  }
  PageStatus status = page_status(session);
  status.recording = recording;
  state_message(list_, status, state_);
  link_.send_state(state_);
}

}  // namespace vdt::viz
