// The ImGui panels: they read the session, the controller and the replay, and
// issue commands through GuiApp::execute. They hold no domain state.

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "gui_app.hpp"
#include "vdt/core/units.hpp"

namespace vdt::gui {

namespace {

// The overlay's state colours: the outlines' (viz::kStateColors).
ImVec4 state_colour(viz::StateMark mark) {
  const render::Rgba c = viz::state_color(mark);
  return {c.r, c.g, c.b, 1.0f};
}
const ImVec4 kFree{0.85f, 0.85f, 0.85f, 1.0f};
const ImVec4 kBound = state_colour(viz::StateMark::Bound);
const ImVec4 kRejected = state_colour(viz::StateMark::Rejected);

// The reason's name (the session's one table), with spaces for the window.
std::string reject_name(RejectReason r) {
  std::string name(to_string(r));
  std::replace(name.begin(), name.end(), '_', ' ');
  return name;
}

const char* motion_name(GripperState::Motion m) {
  return m == GripperState::Motion::Closing   ? "closing"
         : m == GripperState::Motion::Opening ? "opening"
                                              : "idle";
}

// Why the last goal was refused: the session's message, led by the reason's
// name unless the message already starts with it.
std::string reject_text(const SessionState& s) {
  const std::string name = reject_name(s.last_reject);
  const std::string& message = s.last_reject_message;
  if (message.empty())
    return name;
  if (message.rfind(name, 0) == 0)
    return message;
  return name + ": " + message;
}

// The robot's state as one coloured line: free, bound, or rejected with the reason.
void status_line(const SessionState& s, ImVec4& color, std::string& text) {
  if (s.last_reject != RejectReason::None) {
    color = kRejected;
    text = "REJECTED: " + reject_text(s);
  } else if (s.bound) {
    color = kBound;
    text = "BOUND: the robot's hand follows the palm";
  } else {
    color = kFree;
    text = s.sensor_valid ? "FREE" : "FREE (sensor dropout)";
  }
}

// The replay's collisions: a ring at each contact region, labelled with the
// two parts and the depth.
void contact_rings(GuiApp& app, float view_width, float view_height) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImDrawList* draw = ImGui::GetForegroundDrawList();
  const render::Rgba& c = viz::kContactMarkColor;
  const ImU32 color = ImGui::ColorConvertFloat4ToU32(ImVec4(c.r, c.g, c.b, 1.0f));
  for (const viz::ContactMark& m : app.replay_marks()) {
    const auto pixel = app.camera().camera().project_to_pixel(m.p_W, static_cast<int>(view_width),
                                                              static_cast<int>(view_height));
    if (!pixel)
      continue;
    const ImVec2 at(vp->Pos.x + static_cast<float>(pixel->x()),
                    vp->Pos.y + static_cast<float>(pixel->y()));
    draw->AddCircle(at, viz::kContactMarkRadiusPx, color, 32, viz::kContactMarkWidthPx);
    char label[160];
    std::snprintf(label, sizeof label, "%s - %s: %.2f mm", m.part_a.c_str(), m.part_b.c_str(),
                  m_to_mm(m.depth));
    draw->AddText(ImVec2(at.x + 18, at.y - 8), color, label);
  }
}

void view_overlay(GuiApp& app) {
  // Top centre of the view: the state (or the replay's time) in its colour.
  ImVec4 color;
  std::string text;
  if (const workflow::HandEdit* edit = app.hand_edit()) {
    // A waypoint moved by the operator's hand.
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  edit->bound() ? "MOVING WAYPOINT %d: let go to apply"
                                : "WAYPOINT %d: hold Space on the robot's hand to move it",
                  edit->index());
    color = edit->bound() ? kBound : ImVec4(0.45f, 0.75f, 1.0f, 1.0f);
    text = buf;
    if (!edit->rejected().empty()) {
      color = kRejected;
      text += " (" + edit->rejected() + ")";
    }
  } else if (app.ui().show_replay && app.replay()) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "REPLAY  t = %.2f s of %.2f at SP %d%s", app.replay()->time(),
                  app.replay()->end(), app.replay()->clock().speed(),
                  app.replay()->shows_physical_end() ? " (physical end state)" : "");
    color = ImVec4(0.45f, 0.75f, 1.0f, 1.0f);
    text = buf;
  } else {
    status_line(app.controller().session().state(), color, text);
  }
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float view_width = vp->Size.x - app.sidebar_width();
  const ImVec2 size = ImGui::CalcTextSize(text.c_str());
  const ImVec2 at(vp->Pos.x + 0.5f * (view_width - size.x), vp->Pos.y + 8.0f);
  ImDrawList* draw = ImGui::GetForegroundDrawList();
  draw->AddRectFilled(ImVec2(at.x - 8, at.y - 4), ImVec2(at.x + size.x + 8, at.y + size.y + 4),
                      IM_COL32(20, 20, 24, 200), 4.0f);
  draw->AddText(at, ImGui::ColorConvertFloat4ToU32(color), text.c_str());

  if (app.ui().show_replay && app.replay())
    contact_rings(app, view_width, vp->Size.y);

  // A refused goal's reason also beside the robot's hand, where the eye is.
  const TeachSession& session = app.controller().session();
  const SessionState& s = session.state();
  if (app.ui().show_replay || s.last_reject == RejectReason::None)
    return;
  const int view_w = static_cast<int>(view_width), view_h = static_cast<int>(vp->Size.y);
  const auto pixel =
      app.camera().camera().project_to_pixel(session.frames().X_WT.translation(), view_w, view_h);
  if (!pixel)
    return;
  const std::string reason = reject_text(s);
  const float wrap = std::min(440.0f, std::max(120.0f, view_width - 24.0f));
  const ImVec2 box = ImGui::CalcTextSize(reason.c_str(), nullptr, false, wrap);
  // Right of and below the hand, kept inside the view.
  const float x = std::clamp(static_cast<float>(pixel->x()) + 16.0f, 8.0f,
                             std::max(8.0f, view_width - box.x - 8.0f));
  const float y = std::clamp(static_cast<float>(pixel->y()) + 16.0f, 40.0f,
                             std::max(40.0f, vp->Size.y - box.y - 8.0f));
  const ImVec2 label(vp->Pos.x + x, vp->Pos.y + y);
  draw->AddRectFilled(ImVec2(label.x - 6, label.y - 3),
                      ImVec2(label.x + box.x + 6, label.y + box.y + 3), IM_COL32(20, 20, 24, 210),
                      4.0f);
  draw->AddText(nullptr, 0.0f, label, ImGui::ColorConvertFloat4ToU32(kRejected), reason.c_str(),
                nullptr, wrap);
}

// The parts in contact now, by name.
void contact_pairs(const TeachSession& session) {
  const std::vector<ContactPair> pairs = session.touching_pairs();
  if (pairs.empty()) {
    ImGui::Text("in contact: nothing");
    return;
  }
  std::string text = "in contact:";
  for (const ContactPair& p : pairs)
    text += " " + session.world().name(p.a) + " - " + session.world().name(p.b) + ";";
  ImGui::TextWrapped("%s", text.c_str());
}

// The "Robot" tab: joints, tool pose, the teaching state, the view.
void robot_tab(GuiApp& app) {
  const TeachSession& session = app.controller().session();
  const SessionState& s = session.state();
  const RobotModel& robot = session.robot();

  // The joints shown are the view's: the timeline's time in the replay.
  const bool replayed = app.ui().show_replay && app.replay();
  const Joints q = replayed ? app.replay()->instant().q : s.q;
  if (replayed)
    ImGui::TextColored(ImVec4(0.45f, 0.75f, 1.0f, 1.0f), "at the timeline's t = %.2f s",
                       app.replay()->time());

  // Joints: value and where it lies in its range.
  if (ImGui::CollapsingHeader("Joints [deg]", ImGuiTreeNodeFlags_DefaultOpen)) {
    for (int j = 0; j < robot.dof(); ++j) {
      const double lo = robot.lower[j], hi = robot.upper[j];
      const bool ranged = std::isfinite(lo) && std::isfinite(hi) && hi > lo;
      const float fraction = ranged ? static_cast<float>((q[j] - lo) / (hi - lo)) : 0.0f;
      // Prismatic joints in mm, continuous ones without a range.
      const double shown = robot.joint_prismatic[j] ? m_to_mm(q[j]) : rad_to_deg(q[j]);
      const double to_unit = robot.joint_prismatic[j] ? kMmPerM : rad_to_deg(1.0);
      char overlay[128];
      if (ranged)
        std::snprintf(overlay, sizeof overlay, "%s %8.2f  [%.0f, %.0f]", robot.joint_names[j].c_str(),
                      shown, lo * to_unit, hi * to_unit);
      else
        std::snprintf(overlay, sizeof overlay, "%s %8.2f  (continuous)", robot.joint_names[j].c_str(),
                      shown);
      ImGui::ProgressBar(fraction, ImVec2(-1, 0), overlay);
    }
  }

  // The tool centre point in mm and degrees.
  if (ImGui::CollapsingHeader("TCP pose", ImGuiTreeNodeFlags_DefaultOpen)) {
    const Pose5 tcp = tool_pose5(robot, q);
    const Vector3d p = tcp.p_WT * kMmPerM;
    ImGui::Text("position  %8.2f %8.2f %8.2f mm", p.x(), p.y(), p.z());
    ImGui::Text("pitch %7.2f deg   roll %7.2f deg", rad_to_deg(tcp.pitch), rad_to_deg(tcp.roll));
  }

  // Operator, binding, gripper, constraint.
  if (ImGui::CollapsingHeader("Teaching", ImGuiTreeNodeFlags_DefaultOpen)) {
    const Vector3d palm = app.input().X_WP().translation() * kMmPerM;
    ImGui::Text("palm (input) %7.1f %7.1f %7.1f mm", palm.x(), palm.y(), palm.z());
    ImGui::Text("gesture: %s%s", hand::to_string(s.gesture),
                app.input().grasping() ? " (grasp held)" : "");
    ImGui::Text("binding: %s", s.bound ? "bound" : "free");
    const GripperState& g = s.gripper;
    ImGui::Text("gripper: %.2f mm open, %s", m_to_mm(g.opening()), motion_name(g.motion));
    const char* held = g.held >= 0 ? session.scene().objects[g.held].name.c_str() : "(none)";
    ImGui::Text("held object: %s", held);
    ImGui::Text("aux line: %s%s%s", to_string(s.aux.mode), s.aux.hole_name.empty() ? "" : " at ",
                s.aux.hole_name.c_str());
    if (s.aux.mode != AuxState::Mode::Free)
      ImGui::Text("  axis offset %.3f mm", m_to_mm(s.aux.axis_offset));
    const TeachCounters& c = session.counters();
    ImGui::Text("t %.3f s  samples %d  waypoints %d", teaching_time(app, s.t), c.samples,
                c.waypoints);
    ImGui::Text("grasps %d  bindings %d", c.grasps, c.bindings);
    ImGui::TextWrapped(
        "rejected: out of reach %d, joint limit %d, contact %d, gripper blocked %d; "
        "resting in contact (not rejected) %d",
        c.out_of_reach, c.joint_limit, c.contact, c.gripper_blocked, c.rests);
    contact_pairs(session);
  }

  // The view.
  if (ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) {
    const char* names[] = {"Front (1)", "Side (2)", "Top (3)", "Iso (4)"};
    const char* keys[] = {"1", "2", "3", "4"};
    for (int i = 0; i < 4; ++i) {
      if (i)
        ImGui::SameLine();
      if (ImGui::Button(names[i]))
        app.on_key(keys[i], true);
    }
    ImGui::Checkbox("show hand (H)", &app.ui().show_hand);
  }
}

// Always shown, above the tabs: the robot's state, recording, frame rate.
// The live device's lines: source, rate, drops by reason, latency.
void live_status(const LiveInput& live) {
  const LiveStatus st = live.status();
  const auto n = [](std::uint64_t v) { return static_cast<unsigned long long>(v); };
  ImGui::PushTextWrapPos(0.0f);
  ImGui::TextColored(st.stale ? kRejected : ImVec4(1, 1, 1, 1), "live: %s%s", st.source.c_str(),
                     st.stale ? " (no samples)" : "");
  ImGui::PopTextWrapPos();
  ImGui::Text("  %.0f Hz, %llu received, %llu used", st.rate_hz, n(st.counts.received),
              n(st.counts.used));
  const hand::StreamDrops& d = st.counts.drops;
  ImGui::Text("  dropped: %llu malformed, %llu late, %llu duplicate,",
              n(d[hand::DropReason::Malformed]), n(d[hand::DropReason::Late]),
              n(d[hand::DropReason::Duplicate]));
  ImGui::Text("    %llu oversize, %llu token", n(d[hand::DropReason::Oversize]),
              n(d[hand::DropReason::Token]));
  ImGui::Text("  latency to state %.2f ms (p99 %.2f)", 1e3 * st.to_state.median,
              1e3 * st.to_state.p99);
  ImGui::Text("  latency to screen %.1f ms (p99 %.1f)", 1e3 * st.to_frame.median,
              1e3 * st.to_frame.p99);
}

// Problems, each at its timeline time (the unit's); a click jumps there.
void problem_list(GuiApp& app, const std::vector<VerifyProblem>& problems, bool physical) {
  for (size_t i = 0; i < problems.size(); ++i) {
    const VerifyProblem& p = problems[i];
    const double t = app.timeline_time(p, physical);
    char label[320];
    std::snprintf(label, sizeof label, "%7.3f s  wp %d  %s: %s##%s%zu", t, p.waypoint,
                  std::string(to_string(p.kind)).c_str(), p.message.c_str(),
                  physical ? "physical" : "problem", i);
    if (ImGui::Selectable(label))
      app.show_replay_at(t);
  }
}

// Problems shown in the sidebar's header, above the tabs; the rest are in
// the Program tab's Verify section.
constexpr size_t kHeaderProblems = 3;

// Always shown: the last verification's verdict, its goals met and its first
// problems (a click jumps to one), whichever tab is in front.
void verdict_summary(GuiApp& app) {
  const auto& report = app.report();
  if (!report) {
    ImGui::TextDisabled("not verified yet (Program tab: Verify)");
    return;
  }
  const auto& physical = app.physics_result();
  const bool ok = report->ok() && (!physical || physical->ok());
  const std::vector<GoalResult>& goals = physical ? physical->goals : report->goals;
  const long met = static_cast<long>(
      std::count_if(goals.begin(), goals.end(), [](const auto& g) { return g.met; }));
  const size_t problems = report->problems.size() + (physical ? physical->problems.size() : 0);
  ImGui::PushTextWrapPos(0.0f);
  ImGui::TextColored(ok ? kBound : kRejected, "VERIFY %s%s: %ld of %zu goal(s) met, %zu problem(s)",
                     ok ? "OK" : "FAILED", physical ? " (with physics)" : "", met, goals.size(),
                     problems);
  ImGui::PopTextWrapPos();
  std::vector<VerifyProblem> first(
      report->problems.begin(),
      report->problems.begin() + std::min(kHeaderProblems, report->problems.size()));
  problem_list(app, first, false);
  if (physical && first.size() < kHeaderProblems) {
    const size_t room = kHeaderProblems - first.size();
    problem_list(app,
                 std::vector<VerifyProblem>(
                     physical->problems.begin(),
                     physical->problems.begin() + std::min(room, physical->problems.size())),
                 true);
  }
  if (problems > kHeaderProblems)
    ImGui::TextDisabled("%zu more in the Program tab", problems - kHeaderProblems);
}

// GP s, r, t: the force the closes taught from now record (as vdt teach --grip).
void grip_control(GuiApp& app) {
  int* gp = app.ui().grip;
  ImGui::SetNextItemWidth(160);
  const bool changed = ImGui::InputInt3("GP s, r, t", gp);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("starting force s for t x 0.1 s, then retained force r (levels 0..15)");
  if (!changed)
    return;
  gp[0] = std::clamp(gp[0], 0, kMaxGripLevel);
  gp[1] = std::clamp(gp[1], 0, kMaxGripLevel);
  gp[2] = std::clamp(gp[2], 0, 99);  // GP's t, 0.1 s
  Command c("grip");
  c.grip = {gp[0], gp[1], gp[2] / 10.0};
  app.execute(c);
}

void sidebar_header(GuiApp& app) {
  const TeachController& ctl = app.controller();
  const Program& program = ctl.program();
  ImVec4 color;
  std::string text;
  status_line(ctl.session().state(), color, text);
  ImGui::PushTextWrapPos(0.0f);
  ImGui::TextColored(color, "%s", text.c_str());
  ImGui::PopTextWrapPos();
  ImGui::Text("%s: %zu waypoints, %zu gripper events", ctl.recording() ? "recording" : "stopped",
              program.waypoints.size(), program.events.size());
  if (ImGui::Button(ctl.recording() ? "Stop" : "Record"))
    app.execute({ctl.recording() ? "stop" : "record"});
  ImGui::SameLine();
  const workflow::EditHistory& edits = ctl.workspace().edits();
  char undo[48], redo[48];
  std::snprintf(undo, sizeof undo, "Undo (%zu)", edits.undo_steps().size());
  std::snprintf(redo, sizeof redo, "Redo (%zu)", edits.redo_steps().size());
  if (ImGui::Button(undo))
    app.execute({"undo"});
  if (ImGui::IsItemHovered() && edits.can_undo())
    ImGui::SetTooltip("Ctrl+Z: %s", edits.undo_steps().back().description.c_str());
  ImGui::SameLine();
  if (ImGui::Button(redo))
    app.execute({"redo"});
  if (ImGui::IsItemHovered() && edits.can_redo())
    ImGui::SetTooltip("Ctrl+Y: %s", edits.redo_steps().back().description.c_str());
  ImGui::SameLine();
  ImGui::TextDisabled("%.1f fps", app.fps());
  grip_control(app);
  if (app.live() != nullptr)
    live_status(*app.live());
  verdict_summary(app);
}

// Files: program, export, scene, trace, session.
void files_section(GuiApp& app) {
  UiState& ui = app.ui();
  const TeachController& ctl = app.controller();
  if (ImGui::CollapsingHeader("Files", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::InputText("program", ui.program_path, sizeof ui.program_path);
    if (ImGui::Button("Save program"))
      app.execute({"save_program", ui.program_path});
    ImGui::SameLine();
    if (ImGui::Button("Open program"))
      app.execute({"load_program", ui.program_path});
    ImGui::InputText("export", ui.export_path, sizeof ui.export_path);
    const char* formats[] = {"movemaster", "csv", "json"};
    ImGui::SetNextItemWidth(140);
    ImGui::Combo("format", &ui.export_format, formats, 3);
    ImGui::SameLine();
    if (ImGui::Button("Export"))
      app.execute({"export", ui.export_path, formats[ui.export_format]});
    ImGui::InputText("scene", ui.scene_path, sizeof ui.scene_path);
    if (ImGui::Button("Open scene"))
      app.execute({"open_scene", ui.scene_path});
    ImGui::SameLine();
    if (ImGui::Button("Save scene"))
      app.execute({"save_scene", ui.scene_path});
    ImGui::InputText("trace", ui.trace_path, sizeof ui.trace_path);
    if (ImGui::Button(ctl.tracing() ? "Stop trace" : "Record trace"))
      app.execute({ctl.tracing() ? "trace_stop" : "trace_start", ui.trace_path});
    ImGui::SameLine();
    if (ImGui::Button("Play trace"))
      app.execute({"play_trace", ui.trace_path});
    if (ctl.playing_trace())
      ImGui::Text("playing a trace ...");
    ImGui::InputText("session", ui.session_path, sizeof ui.session_path);
    if (ImGui::Button("Save session"))
      app.execute({"save_session", ui.session_path});
    ImGui::SameLine();
    if (ImGui::Button("Open session"))
      app.execute({"open_session", ui.session_path});
  }
}

// The "Program" tab: waypoints, timeline, refine, verify, files.
void program_tab(GuiApp& app) {
  UiState& ui = app.ui();
  if (ImGui::CollapsingHeader("Waypoints", ImGuiTreeNodeFlags_DefaultOpen))
    program_editor(app);
  if (ImGui::CollapsingHeader("Timeline", ImGuiTreeNodeFlags_DefaultOpen))
    timeline_panel(app);

  // Refinement.
  if (ImGui::CollapsingHeader("Refine", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::SetNextItemWidth(120);
    ImGui::InputFloat("mm", &ui.tolerance_mm, 0.1f, 1.0f, "%.2f");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(120);
    ImGui::InputFloat("deg", &ui.tolerance_deg, 0.1f, 1.0f, "%.2f");
    if (ImGui::Button("Refine (replay-checked shortcuts)"))
      app.execute({"refine", "", "movemaster", ui.tolerance_mm, ui.tolerance_deg});
    if (const auto& r = app.refine_result())
      ImGui::Text("%d -> %d points, max %.3f mm / %.3f deg", r->points_before, r->points_after,
                  m_to_mm(r->max_deviation_m), rad_to_deg(r->max_deviation_rad));
  }

  // Verification and its replay.
  if (ImGui::CollapsingHeader("Verify", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (ImGui::Button("Verify by replay"))
      app.execute({"verify"});
    ImGui::SameLine();
    bool physics = ui.physics;
    if (ImGui::Checkbox("physics", &physics)) {
      Command toggle("physics");
      toggle.on = physics;
      app.execute(toggle);
    }
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("verify also with weight and friction (MuJoCo, as vdt verify --physics)");
    ImGui::SameLine();
    if (ImGui::Button(ui.show_replay ? "Live view" : "Replay view"))
      app.execute({ui.show_replay ? "live" : "replay"});
    if (const auto& report = app.report()) {
      ImGui::TextColored(report->ok() ? kBound : kRejected,
                         "%s: %zu problem(s), %ld configurations", report->ok() ? "OK" : "FAILED",
                         report->problems.size(), report->configurations_checked);
      ImGui::PushTextWrapPos(0.0f);
      for (const GoalResult& g : report->goals)
        ImGui::TextColored(g.met ? kBound : kRejected, "goal %s: %s", g.met ? "met" : "not met",
                           g.detail.c_str());
      ImGui::PopTextWrapPos();
      problem_list(app, report->problems, false);
    }
    if (const auto& physical = app.physics_result()) {
      ImGui::TextColored(physical->ok() ? kBound : kRejected,
                         "physics (MuJoCo): %zu problem(s), %.2f s simulated in %.2f s",
                         physical->problems.size(), physical->simulated, physical->wall);
      ImGui::PushTextWrapPos(0.0f);
      for (const GoalResult& g : physical->goals)
        ImGui::TextColored(g.met ? kBound : kRejected, "goal %s physically: %s",
                           g.met ? "met" : "not met", g.detail.c_str());
      ImGui::PopTextWrapPos();
      problem_list(app, physical->problems, true);
    }
  }

  files_section(app);
}

// The "Help" tab: the controls and the steps of a pick-and-place, so the
// window can be used without the manual (docs/gui.md has the same).
void help_tab() {
  // The mouse; the keys come from kKeys, the table the key callback reads.
  static const char* const kMouse[][2] = {
      {"left-drag", "move the palm in the view plane"},
      {"wheel", "move the palm in depth (5 mm a notch)"},
      {"Shift + left-drag", "turn the palm"},
      {"right button (held)", "grasp gesture, as Space"},
      {"right-drag, Alt + left-drag", "orbit the camera"},
      {"middle-drag", "pan the camera"},
      {"Ctrl + wheel", "zoom"},
      {"Ctrl+Z / Ctrl+Y", "undo / redo the last edit or taught segment"},
      {"Esc", "close the window"},
  };
  const auto row = [](const char* input, const char* effect) {
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(input);
    ImGui::TableNextColumn();
    ImGui::TextWrapped("%s", effect);
  };
  if (ImGui::CollapsingHeader("Controls", ImGuiTreeNodeFlags_DefaultOpen) &&
      ImGui::BeginTable("controls", 2, ImGuiTableFlags_RowBg)) {
    ImGui::TableSetupColumn("input", ImGuiTableColumnFlags_WidthFixed,
                            ImGui::CalcTextSize("right-drag, Alt + left-drag").x);
    ImGui::TableSetupColumn("effect", ImGuiTableColumnFlags_WidthStretch);
    for (const auto& r : kMouse)
      row(r[0], r[1]);
    for (const KeySpec& k : kKeys)
      row(k.name, k.help);
    ImGui::EndTable();
  }
  if (ImGui::CollapsingHeader("Script commands") &&
      ImGui::BeginTable("commands", 2, ImGuiTableFlags_RowBg)) {
    for (const CommandSpec& c : kCommands)
      row(c.name, c.help);
    ImGui::EndTable();
  }
  if (ImGui::CollapsingHeader("Teaching a pick-and-place", ImGuiTreeNodeFlags_DefaultOpen)) {
    static const char* const kSteps[] = {
        "The palm starts on the robot's hand: hold Space to bind (the top line turns cyan, the "
        "robot is outlined).",
        "Drag the palm over the object and down with the wheel until the object is between "
        "the fingers (the green grasp zone).",
        "Press C: the fingers close until they touch; the object now moves with the gripper.",
        "Carry it to its place, press O to release it, then let go of Space.",
        "Program tab: Stop freezes the program; Refine removes redundant points; Verify "
        "replays it and lists problems (click one to jump to it); Export writes the "
        "MOVEMASTER program.",
        "Undo (Ctrl+Z) takes back the last edit or taught segment; a magenta label beside the "
        "hand says why a move was refused.",
        "Program tab: click a waypoint to see the robot there, edit its pose by numbers or "
        "hold Space on the robot's hand and move it, delete or insert; scrub the timeline "
        "(the unit's time at SP 5) to see any time and every problem.",
    };
    for (size_t i = 0; i < sizeof kSteps / sizeof kSteps[0]; ++i)
      ImGui::TextWrapped("%zu. %s", i + 1, kSteps[i]);
  }
}

// Lines of the status history shown at once at the foot; more scroll.
constexpr float kStatusFooterLines = 4.0f;

// The status history at the foot of the sidebar: the last commands' outcomes
// (errors in the rejected colour), newest at the bottom, scrollable.
void status_footer(UiState& ui) {
  if (ui.status_history.empty())
    return;
  ImGui::Separator();
  ImGui::BeginChild("status history", ImVec2(0, 0), false, ImGuiWindowFlags_HorizontalScrollbar);
  for (const StatusLine& line : ui.status_history)
    ImGui::TextColored(line.error ? kRejected : kFree, "%7.2f s  %s", line.t, line.text.c_str());
  if (ui.status_scroll) {
    ImGui::SetScrollHereY(1.0f);
    ui.status_scroll = false;
  }
  ImGui::EndChild();
}

// One tab: brought forward when a command asked for it; its content fills
// what the header and the footer leave.
template <typename Content>
void tab_item(GuiApp& app, Tab tab, const char* name, float footer, Content&& content) {
  const ImGuiTabItemFlags flags =
      app.ui().select_tab == tab ? ImGuiTabItemFlags_SetSelected : ImGuiTabItemFlags_None;
  if (!ImGui::BeginTabItem(name, nullptr, flags))
    return;
  ImGui::BeginChild(name, ImVec2(0, -footer));
  content();
  ImGui::EndChild();
  ImGui::EndTabItem();
}

}  // namespace

void UiState::post_status(std::string text, bool error, double t) {
  status = std::move(text);
  status_error = error;
  status_history.push_back({status, error, t});
  while (status_history.size() > kStatusHistoryLines)
    status_history.pop_front();
  status_scroll = true;
}

double teaching_time(const GuiApp& app, double t) {
  const TeachController& ctl = app.controller();
  double start = ctl.history().empty() ? t : ctl.session().start_time();
  if (!ctl.program().waypoints.empty())
    start = std::min(start, ctl.program().waypoints.front().t);
  return t - start;
}

float sidebar_width_for(float window_width) {
  return std::clamp(0.32f * window_width, 300.0f, 420.0f);
}

void draw_panels(GuiApp& app) {
  view_overlay(app);
  // One sidebar docked to the right edge, full height: it never covers the
  // view, which is drawn only in the rest of the window.
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float width = app.sidebar_width();
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + vp->Size.x - width, vp->Pos.y), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(width, vp->Size.y), ImGuiCond_Always);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                 ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoTitleBar |
                                 ImGuiWindowFlags_NoBringToFrontOnFocus;
  ImGui::PushStyleColor(ImGuiCol_WindowBg, IM_COL32(16, 16, 18, 255));  // opaque
  ImGui::Begin("vdt", nullptr, flags);
  ImGui::PopStyleColor();
  sidebar_header(app);
  // The tabs fill what the header and the status footer leave.
  const float footer = app.ui().status_history.empty()
                           ? 0.0f
                           : kStatusFooterLines * ImGui::GetTextLineHeightWithSpacing() +
                                 ImGui::GetStyle().ScrollbarSize;
  if (ImGui::BeginTabBar("tabs")) {
    tab_item(app, Tab::Robot, "Robot", footer, [&] { robot_tab(app); });
    tab_item(app, Tab::Program, "Program", footer, [&] { program_tab(app); });
    tab_item(app, Tab::Help, "Help", footer, [] { help_tab(); });
    ImGui::EndTabBar();
  }
  app.ui().select_tab.reset();
  status_footer(app.ui());
  ImGui::End();
}

}  // namespace vdt::gui
