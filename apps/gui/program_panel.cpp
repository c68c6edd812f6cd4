// The Program tab's editor and timeline: the waypoint list (time, pose,
// joints, opening, events), the selected waypoint's pose by numbers with the
// IK's verdict, the edit buttons, the gripper events, and a timeline over the
// program with the verification's problems marked and the joints and the
// opening plotted against time. The panels issue commands (commands.cpp);
// the workspace (workflow/workspace.hpp) does the edits.

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "gui_app.hpp"
#include "vdt/core/units.hpp"

namespace vdt::gui {

namespace {

const ImU32 kProblemMark = IM_COL32(255, 70, 60, 255);
const ImU32 kPhysicalMark = IM_COL32(255, 120, 230, 255);
const ImU32 kWaypointTick = IM_COL32(150, 150, 160, 255);
const ImU32 kEventMark = IM_COL32(255, 210, 60, 255);
const ImU32 kPlayHead = IM_COL32(90, 180, 255, 255);
const ImU32 kLimitLine = IM_COL32(255, 90, 80, 200);
const ImU32 kTrack = IM_COL32(40, 40, 48, 255);
/// Height of the timeline strip and of each plot [pixels].
constexpr float kTimelineHeight = 22.0f;
constexpr float kPlotHeight = 34.0f;
/// A click this close to a problem's mark jumps to it [pixels].
constexpr float kMarkSnap = 5.0f;

// The gripper events at waypoint i, as "GC cube, GO".
std::string events_at(const Program& p, int i) {
  std::string s;
  for (const GripperEvent& e : p.events) {
    if (e.waypoint != i)
      continue;
    s += (s.empty() ? "" : ", ") + std::string(e.action == GripperAction::Close ? "GC" : "GO");
    if (!e.object.empty())
      s += " " + e.object;
  }
  return s;
}

// The waypoint list's columns: the header and the widest text of each.
struct WaypointColumn {
  const char* header;
  const char* sample;  // its widest text, to size the column
};
constexpr WaypointColumn kWaypointColumns[] = {
    {"#", "0000"},
    {"move", "MO"},
    {"t [s]", "0000.00"},
    {"x y z [mm]", "-000.0 -000.0 -000.0"},
    {"pitch roll [deg]", "-000.0 -000.0"},
    {"J1..J5 [deg]", "-000.0 -000.0 -000.0 -000.0 -000.0"},
    {"open [mm]", "00.0"},
    {"held", "object_name"},
    {"events", "GC object_name"},
};
/// Height of the waypoint list [pixels].
constexpr float kWaypointListHeight = 170.0f;

// One waypoint's row; a click on it selects it.
void waypoint_row(GuiApp& app, const Program& program, int i) {
  const Waypoint& w = program.waypoints[i];
  const Vector3d p = w.pose.p_WT * kMmPerM;
  ImGui::TableNextRow();
  ImGui::TableNextColumn();
  char label[32];
  std::snprintf(label, sizeof label, "%d##wp%d", i, i);
  if (ImGui::Selectable(label, app.ui().selected == i, ImGuiSelectableFlags_SpanAllColumns)) {
    Command c("select_waypoint");
    c.index = i;
    app.execute(c);
  }
  ImGui::TableNextColumn();
  ImGui::TextUnformatted(w.motion == Motion::Straight ? "MS" : "MO");
  ImGui::TableNextColumn();
  ImGui::Text("%.2f", teaching_time(app, w.t));
  ImGui::TableNextColumn();
  ImGui::Text("%.1f %.1f %.1f", p.x(), p.y(), p.z());
  ImGui::TableNextColumn();
  ImGui::Text("%.1f %.1f", rad_to_deg(w.pose.pitch), rad_to_deg(w.pose.roll));
  ImGui::TableNextColumn();
  ImGui::Text("%.1f %.1f %.1f %.1f %.1f", rad_to_deg(w.q[0]), rad_to_deg(w.q[1]),
              rad_to_deg(w.q[2]), rad_to_deg(w.q[3]), rad_to_deg(w.q[4]));
  ImGui::TableNextColumn();
  ImGui::Text("%.1f", m_to_mm(w.opening));
  ImGui::TableNextColumn();
  ImGui::TextUnformatted(w.held.c_str());
  ImGui::TableNextColumn();
  ImGui::TextUnformatted(events_at(program, i).c_str());
}

// The waypoint list: a table whose columns keep their width and scroll
// sideways in a narrow sidebar (the header stays); a click selects a
// waypoint (the view shows the robot there).
void waypoint_table(GuiApp& app, const Program& program) {
  const ImGuiTableFlags flags = ImGuiTableFlags_ScrollX | ImGuiTableFlags_ScrollY |
                                ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersOuter |
                                ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_Resizable;
  constexpr int kColumns = static_cast<int>(sizeof kWaypointColumns / sizeof kWaypointColumns[0]);
  if (!ImGui::BeginTable("waypoints", kColumns, flags, ImVec2(0, kWaypointListHeight)))
    return;
  ImGui::TableSetupScrollFreeze(1, 1);
  for (const WaypointColumn& c : kWaypointColumns)
    ImGui::TableSetupColumn(
        c.header, ImGuiTableColumnFlags_WidthFixed,
        std::max(ImGui::CalcTextSize(c.sample).x, ImGui::CalcTextSize(c.header).x));
  ImGui::TableHeadersRow();
  if (app.ui().scroll_to_selected) {
    // The selection a command made, two rows below the top.
    const float row = ImGui::GetTextLineHeightWithSpacing();
    ImGui::SetScrollY(std::max(0, app.ui().selected - 2) * row);
    app.ui().scroll_to_selected = false;
  }
  ImGuiListClipper clipper;
  clipper.Begin(static_cast<int>(program.waypoints.size()));
  while (clipper.Step())
    for (int i = clipper.DisplayStart; i < clipper.DisplayEnd; ++i)
      waypoint_row(app, program, i);
  ImGui::EndTable();
}

// The selected waypoint: its pose by numbers (with the IK's verdict as typed)
// and the edits.
void waypoint_editor(GuiApp& app, const Program& program) {
  UiState& ui = app.ui();
  const int i = ui.selected;
  if (i < 0 || i >= static_cast<int>(program.waypoints.size())) {
    ImGui::TextDisabled("select a waypoint to edit it");
    if (ImGui::Button("Insert at the robot's pose"))
      app.execute({"insert_waypoint"});
    return;
  }
  ImGui::TextDisabled("or hold Space on the robot's hand in the view and move it");
  ImGui::InputFloat3("x y z [mm]", ui.edit_position_mm, "%.1f");
  ImGui::SetNextItemWidth(100);
  ImGui::InputFloat("pitch", &ui.edit_pitch_deg, 0, 0, "%.1f");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(100);
  ImGui::InputFloat("roll [deg]", &ui.edit_roll_deg, 0, 0, "%.1f");
  Command set("set_waypoint");
  set.index = i;
  set.pose.p_WT =
      Vector3d(ui.edit_position_mm[0], ui.edit_position_mm[1], ui.edit_position_mm[2]) / kMmPerM;
  set.pose.pitch = deg_to_rad(ui.edit_pitch_deg);
  set.pose.roll = deg_to_rad(ui.edit_roll_deg);
  // The IK's verdict on the pose as typed (the replay check runs on Apply).
  const RobotModel& robot = app.controller().robot();
  const IkResult ik = solve_ik(robot, set.pose, program.waypoints[i].q);
  ImGui::PushTextWrapPos(0.0f);
  if (ik.ok())
    ImGui::TextColored(ImVec4(0.35f, 0.95f, 0.45f, 1), "reachable");
  else
    ImGui::TextColored(ImVec4(1, 0.35f, 0.3f, 1), "%s", ik.message(robot).c_str());
  ImGui::PopTextWrapPos();
  if (ImGui::Button("Apply"))
    app.execute(set);
  ImGui::SameLine();
  Command del("delete_waypoint");
  del.index = i;
  if (ImGui::Button("Delete"))
    app.execute(del);
  ImGui::SameLine();
  if (ImGui::Button("Insert after"))
    app.execute({"insert_waypoint"});
  if (i > 0) {
    ImGui::SameLine();
    const bool straight = program.waypoints[i].motion == Motion::Straight;
    Command motion("set_motion");
    motion.index = i;
    motion.motion = straight ? "joint" : "straight";
    if (ImGui::Button(straight ? "Make joint (MO)" : "Make straight (MS)"))
      app.execute(motion);
  }
}

// The gripper events, each movable to the selected waypoint.
void event_list(GuiApp& app, const Program& program) {
  for (size_t e = 0; e < program.events.size(); ++e) {
    const GripperEvent& ev = program.events[e];
    ImGui::Text("%zu: %s %s at waypoint %d", e, ev.action == GripperAction::Close ? "GC" : "GO",
                ev.object.c_str(), ev.waypoint);
    if (app.ui().selected >= 0 && app.ui().selected != ev.waypoint) {
      ImGui::SameLine();
      char label[48];
      std::snprintf(label, sizeof label, "to %d##ev%zu", app.ui().selected, e);
      Command move("move_event");
      move.event_index = static_cast<int>(e);
      move.index = app.ui().selected;
      if (ImGui::SmallButton(label))
        app.execute(move);
    }
  }
}

// x of program time t on a strip from x0, w pixels wide, over [t0, t1].
float x_of(double t, double t0, double t1, float x0, float w) {
  return x0 + static_cast<float>(t1 > t0 ? (t - t0) / (t1 - t0) : 0.0) * w;
}

// Calls visit(timeline time, physical) for each problem of the last
// verification: the replay's and, with physics, the physical run's.
template <typename Visit>
void for_each_problem_time(const GuiApp& app, Visit&& visit) {
  if (const auto& report = app.report())
    for (const VerifyProblem& pr : report->problems)
      visit(app.timeline_time(pr, false), false);
  if (const auto& physical = app.physics_result())
    for (const VerifyProblem& pr : physical->problems)
      visit(app.timeline_time(pr, true), true);
}

// The scrubber on the unit's time: waypoints ticked, events and problems
// marked (the replay's above, the physical run's below), the play head; a
// click or drag seeks, a click on a problem's mark jumps to it.
void timeline_strip(GuiApp& app, ProgramReplay& replay) {
  const double t0 = replay.begin(), t1 = replay.end();
  const ImVec2 at = ImGui::GetCursorScreenPos();
  const float w = std::max(40.0f, ImGui::GetContentRegionAvail().x);
  ImGui::InvisibleButton("timeline", ImVec2(w, kTimelineHeight));
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const float bottom = at.y + kTimelineHeight;
  draw->AddRectFilled(at, ImVec2(at.x + w, bottom), kTrack, 3.0f);
  const Program& p = replay.program();
  // A tick per waypoint, at most one a pixel.
  float last_tick = -1e9f;
  for (size_t i = 0; i < p.waypoints.size(); ++i) {
    const float x = x_of(replay.waypoint_time(static_cast<int>(i)), t0, t1, at.x, w);
    if (x - last_tick < 1.0f)
      continue;
    draw->AddLine(ImVec2(x, at.y + 14), ImVec2(x, bottom), kWaypointTick);
    last_tick = x;
  }
  for (const GripperEvent& e : p.events)
    draw->AddCircleFilled(ImVec2(x_of(replay.waypoint_time(e.waypoint), t0, t1, at.x, w), at.y + 7),
                          3.0f, kEventMark);
  for_each_problem_time(app, [&](double t, bool physical) {
    const float x = x_of(t, t0, t1, at.x, w);
    if (physical)
      draw->AddTriangleFilled(ImVec2(x - 4, bottom), ImVec2(x + 4, bottom), ImVec2(x, bottom - 9),
                              kPhysicalMark);
    else
      draw->AddTriangleFilled(ImVec2(x - 4, at.y), ImVec2(x + 4, at.y), ImVec2(x, at.y + 9),
                              kProblemMark);
  });
  const float head = x_of(replay.time(), t0, t1, at.x, w);
  draw->AddLine(ImVec2(head, at.y), ImVec2(head, bottom), kPlayHead, 2.0f);
  if (!ImGui::IsItemActive() || w <= 0)
    return;
  // Seek; a click near a problem's mark snaps to its time.
  const float mx = ImGui::GetIO().MousePos.x;
  double t = t0 + std::clamp((mx - at.x) / w, 0.0f, 1.0f) * (t1 - t0);
  if (ImGui::IsItemClicked())
    for_each_problem_time(app, [&](double pt, bool) {
      if (std::abs(x_of(pt, t0, t1, at.x, w) - mx) <= kMarkSnap)
        t = pt;
    });
  app.show_replay_at(t);
}

// One plot: a value at each waypoint against time, its limits drawn.
template <typename Value>
void plot_row(const char* label, const ProgramReplay& replay, double lo, double hi, Value&& value) {
  const Program& p = replay.program();
  const double t0 = replay.begin(), t1 = replay.end(), now = replay.time();
  const ImVec2 at = ImGui::GetCursorScreenPos();
  const float w = std::max(40.0f, ImGui::GetContentRegionAvail().x);
  ImGui::Dummy(ImVec2(w, kPlotHeight));
  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->AddRectFilled(at, ImVec2(at.x + w, at.y + kPlotHeight), kTrack);
  // The value range with a margin, so the limits show as lines inside.
  const double margin = 0.08 * (hi - lo);
  const double v0 = lo - margin, v1 = hi + margin;
  const auto y_of = [&](double v) {
    return at.y + kPlotHeight - static_cast<float>((v - v0) / (v1 - v0)) * kPlotHeight;
  };
  draw->AddLine(ImVec2(at.x, y_of(lo)), ImVec2(at.x + w, y_of(lo)), kLimitLine);
  draw->AddLine(ImVec2(at.x, y_of(hi)), ImVec2(at.x + w, y_of(hi)), kLimitLine);
  // At most one point a pixel, as one polyline (the buffer kept between frames).
  static std::vector<ImVec2> points;
  points.clear();
  const size_t n = p.waypoints.size();
  const size_t stride = std::max<size_t>(1, n / static_cast<size_t>(w));
  for (size_t i = 0; i < n; i += stride)
    points.emplace_back(x_of(replay.waypoint_time(static_cast<int>(i)), t0, t1, at.x, w),
                        y_of(value(p.waypoints[i])));
  draw->AddPolyline(points.data(), static_cast<int>(points.size()), IM_COL32(230, 230, 235, 255),
                    ImDrawFlags_None, 1.5f);
  const float head = x_of(now, t0, t1, at.x, w);
  draw->AddLine(ImVec2(head, at.y), ImVec2(head, at.y + kPlotHeight), kPlayHead);
  draw->AddText(ImVec2(at.x + 4, at.y + 2), IM_COL32(200, 200, 210, 255), label);
}

// Joints and opening against time, the joints' ranges and the gripper's drawn.
void plots(const ProgramReplay& replay) {
  const RobotModel& robot = replay.robot();
  for (int j = 0; j < robot.dof(); ++j) {
    char label[96];
    // A continuous joint is plotted over one turn about zero.
    const double lo = std::isfinite(robot.lower[j]) ? robot.lower[j] : -kPi;
    const double hi = std::isfinite(robot.upper[j]) ? robot.upper[j] : kPi;
    std::snprintf(label, sizeof label, "%s [%.0f, %.0f] %s", robot.joint_names[j].c_str(),
                  robot.joint_prismatic[j] ? m_to_mm(lo) : rad_to_deg(lo),
                  robot.joint_prismatic[j] ? m_to_mm(hi) : rad_to_deg(hi),
                  robot.joint_prismatic[j] ? "mm" : "deg");
    plot_row(label, replay, lo, hi,
             [j](const Waypoint& w) { return w.q[j]; });
  }
  plot_row("opening [0, max] mm", replay, 0.0, robot.max_opening,
           [](const Waypoint& w) { return w.opening; });
}

}  // namespace

void program_editor(GuiApp& app) {
  const Program& program = app.controller().program();
  ImGui::Text("%zu waypoints, %zu events%s", program.waypoints.size(), program.events.size(),
              app.controller().recording() ? " (recording goes on after an edit)" : "");
  waypoint_table(app, program);
  waypoint_editor(app, program);
  if (!program.events.empty() && ImGui::TreeNode("Gripper events")) {
    event_list(app, program);
    ImGui::TreePop();
  }
}

void timeline_panel(GuiApp& app) {
  const Program& program = app.controller().program();
  if (program.waypoints.empty()) {
    ImGui::TextDisabled("no program yet: teach, then Stop");
    return;
  }
  ProgramReplay* replay = app.replay();
  if (replay)
    ImGui::TextWrapped("the unit's time at SP %d: %.2f s (taught in %.2f s)",
                       replay->clock().speed(), replay->end(),
                       program.waypoints.back().t - program.waypoints.front().t);
  if (!replay) {
    if (ImGui::Button("Show the timeline"))
      app.execute({"replay"});
    return;
  }
  if (ImGui::Button(replay->playing ? "Pause" : "Play"))
    app.execute({"play"});
  ImGui::SameLine();
  if (ImGui::Button("<"))
    replay->step_back();
  ImGui::SameLine();
  if (ImGui::Button(">"))
    replay->step_forward();
  ImGui::SameLine();
  ImGui::Text("t = %.2f s of %.2f (taught at %.2f s)", replay->time(), replay->end(),
              teaching_time(app, replay->program_time()));
  timeline_strip(app, *replay);
  ImGui::Checkbox("plots", &app.ui().show_plots);
  if (app.ui().show_plots)
    plots(*replay);
}

}  // namespace vdt::gui
