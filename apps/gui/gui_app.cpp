#include "gui_app.hpp"

#include "back_buffer.hpp"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <dlfcn.h>
#include <link.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string_view>

#include <nlohmann/json.hpp>

#include "vdt/core/environment_error.hpp"
#include "vdt/core/error.hpp"
#include "vdt/core/units.hpp"
#include "vdt/render/renderer.hpp"
#include "vdt/teach/live.hpp"

namespace vdt::gui {

namespace {

// The last GLFW error, for the message when the window cannot be opened.
std::string g_glfw_error;

void on_glfw_error(int code, const char* text) {
  g_glfw_error = "GLFW error " + std::to_string(code) + ": " + (text ? text : "");
}

GuiApp& app_of(GLFWwindow* window) {
  return *static_cast<GuiApp*>(glfwGetWindowUserPointer(window));
}

Modifiers modifiers_of(GLFWwindow* window) {
  const auto down = [&](int a, int b) {
    return glfwGetKey(window, a) == GLFW_PRESS || glfwGetKey(window, b) == GLFW_PRESS;
  };
  return {down(GLFW_KEY_LEFT_SHIFT, GLFW_KEY_RIGHT_SHIFT),
          down(GLFW_KEY_LEFT_CONTROL, GLFW_KEY_RIGHT_CONTROL),
          down(GLFW_KEY_LEFT_ALT, GLFW_KEY_RIGHT_ALT)};
}

// The keys the view listens to (kKeys), by GLFW code; the keypad's digits
// are the digits.
const char* key_name(int key) {
  if (key >= GLFW_KEY_KP_0 && key <= GLFW_KEY_KP_9)
    key = GLFW_KEY_0 + (key - GLFW_KEY_KP_0);
  const KeySpec* k = find_key(key);
  return k ? k->name : nullptr;
}

// Mesa's DRI drivers leave allocations behind when glfwTerminate unloads them
// (LeakSanitizer then reports leaks from an unknown module). Keep the loaded
// GL libraries and drivers mapped until the process ends, as the renderer
// keeps its EGL display.
void keep_gl_drivers_loaded() {
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void*) {
        const std::string_view name = info->dlpi_name ? info->dlpi_name : "";
        const bool gl = name.find("_dri.so") != std::string_view::npos ||
                        name.find("libGL") != std::string_view::npos ||
                        name.find("libgallium") != std::string_view::npos;
        if (gl)
          dlopen(info->dlpi_name, RTLD_LAZY | RTLD_NOLOAD | RTLD_NODELETE);
        return 0;
      },
      nullptr);
}

// A relative scene path that does not exist here is looked up in the source
// tree, so the default scenes/pick_and_place.json works from any directory.
std::string resolve_scene_path(const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty() || fs::path(path).is_absolute() || fs::exists(path))
    return path;
#ifdef VDT_GUI_SOURCE_DIR
  const fs::path in_source = fs::path(VDT_GUI_SOURCE_DIR) / path;
  if (fs::exists(in_source))
    return in_source.string();
#endif
  return path;
}

}  // namespace

/// Buttons pressed in the view (not on a panel) and the last cursor position.
struct GuiApp::MouseState {
  bool left = false, right = false, middle = false;
  double x = 0, y = 0;
  bool has_position = false;
};

GuiApp::GuiApp(const GuiOptions& options)
    : options_(options), mouse_(std::make_unique<MouseState>()) {
  options_.scene = resolve_scene_path(options_.scene);
  // Inputs first, so a bad scene or script fails before a window opens.
  controller_ = std::make_unique<TeachController>(options_.scene);
  if (!options_.script.empty())
    script_ = load_script(options_.script);
  const render::CameraView view = render::parse_camera_view(options_.camera);
  input_.set_palm(palm_on_robot_hand(controller_->session()));
  std::snprintf(ui_.scene_path, sizeof ui_.scene_path, "%s", options_.scene.c_str());
  if (!options_.input.empty())
    open_live_input();
  if (!options_.trace.empty())
    controller_->start_trace(options_.trace, trace_source());

  // The window with an OpenGL 3.3 core context.
  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit())
    throw EnvironmentError("cannot initialise GLFW (no display?): " + g_glfw_error);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SAMPLES, options_.msaa_samples > 1 ? options_.msaa_samples : 0);
  const std::string title = "vdt gui - " + options_.scene;
  window_ = glfwCreateWindow(options_.width, options_.height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    glfwTerminate();
    throw EnvironmentError("cannot open an OpenGL 3.3 core window: " + g_glfw_error);
  }
  glfwMakeContextCurrent(window_);
  keep_gl_drivers_loaded();
  // Scripted runs go as fast as they can; interactive ones follow the display.
  glfwSwapInterval(options_.frames > 0 ? 0 : 1);
  glfwSetWindowUserPointer(window_, this);
  install_callbacks();

  // Dear ImGui on top of our callbacks (it chains to them); no imgui.ini.
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window_, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  // The renderer in this context; what the named views frame.
  render::RenderOptions render_options;
  render_options.msaa_samples = 1;
  render_options.shadow_map_size = options_.shadow_map_size;
  render_options.soft_shadows = false;  // one PCF tap: llvmpipe's frame time halves
  renderer_ = std::make_unique<render::Renderer>(render_options);
  viz::build_draw_list(controller_->session(), viz_, list_);
  frame_box_W_ = list_.bounds();
  set_view(view);
}

GuiApp::~GuiApp() {
  if (!window_)
    return;
  glfwMakeContextCurrent(window_);
  renderer_.reset();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window_);
  glfwTerminate();
}

void GuiApp::install_callbacks() {
  glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int button, int action, int) {
    GuiApp& app = app_of(w);
    const bool down = action == GLFW_PRESS;
    // A press on a panel belongs to the panel; a release always ends our drag.
    if (down && ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureMouse)
      return;
    MouseState& m = *app.mouse_;
    if (button == GLFW_MOUSE_BUTTON_LEFT)
      m.left = down;
    if (button == GLFW_MOUSE_BUTTON_MIDDLE)
      m.middle = down;
    if (button == GLFW_MOUSE_BUTTON_RIGHT) {
      m.right = down;
      app.on_button(MouseButton::Right, down);
    }
  });
  glfwSetCursorPosCallback(window_, [](GLFWwindow* w, double x, double y) {
    GuiApp& app = app_of(w);
    MouseState& m = *app.mouse_;
    const double dx = m.has_position ? x - m.x : 0, dy = m.has_position ? y - m.y : 0;
    m.x = x, m.y = y, m.has_position = true;
    if (dx == 0 && dy == 0)
      return;
    const Modifiers mods = modifiers_of(w);
    if (m.left)
      app.on_drag(dx, dy, MouseButton::Left, mods);
    else if (m.right)
      app.on_drag(dx, dy, MouseButton::Right, mods);
    else if (m.middle)
      app.on_drag(dx, dy, MouseButton::Middle, mods);
  });
  glfwSetScrollCallback(window_, [](GLFWwindow* w, double, double yoffset) {
    if (ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureMouse)
      return;
    app_of(w).on_scroll(yoffset, modifiers_of(w));
  });
  glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int) {
    if (action == GLFW_REPEAT)
      return;
    if (key == GLFW_KEY_ESCAPE && action == GLFW_PRESS)
      glfwSetWindowShouldClose(w, GLFW_TRUE);
    const bool typing = ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureKeyboard;
    // Ctrl+Z / Ctrl+Y: undo / redo (not while typing: the field's own).
    if (action == GLFW_PRESS && !typing && modifiers_of(w).ctrl &&
        (key == GLFW_KEY_Z || key == GLFW_KEY_Y)) {
      app_of(w).execute({key == GLFW_KEY_Z ? "undo" : "redo"});
      return;
    }
    const char* name = key_name(key);
    if (!name)
      return;
    const bool down = action == GLFW_PRESS;
    // Typing in a text field is not teaching; releasing Space always ends the grasp.
    if (typing && !(key == GLFW_KEY_SPACE && !down))
      return;
    app_of(w).on_key(name, down);
  });
}

void GuiApp::on_drag(double dx, double dy, MouseButton button, const Modifiers& mods) {
  int width = 0, height = 0;
  glfwGetWindowSize(window_, &width, &height);
  switch (button) {
    case MouseButton::Left:
      if (mods.alt)
        camera_.orbit(dx, dy);
      else if (mods.shift)
        input_.turn(dx, dy, camera_.camera());
      else
        input_.drag(dx, dy, camera_.camera(), height);
      break;
    case MouseButton::Right:
      camera_.orbit(dx, dy);
      break;
    case MouseButton::Middle:
      camera_.pan(dx, dy, height);
      break;
  }
}

void GuiApp::on_scroll(double notches, const Modifiers& mods) {
  if (mods.ctrl)
    camera_.zoom(notches);
  else
    input_.push(notches, camera_.camera());
}

void GuiApp::on_button(MouseButton button, bool down) {
  if (button == MouseButton::Right)
    input_.set_grasp_button(down);
}

void GuiApp::on_key(const std::string& key, bool down) {
  if (key == "space")
    input_.set_grasp_key(down);
  if (!down)
    return;
  if (key == "c")
    input_.press_close();
  else if (key == "o")
    input_.press_open();
  else if (key == "h")
    ui_.show_hand = !ui_.show_hand;
  else if (key == "1")
    set_view(render::CameraView::kFront);
  else if (key == "2")
    set_view(render::CameraView::kSide);
  else if (key == "3")
    set_view(render::CameraView::kTop);
  else if (key == "4")
    set_view(render::CameraView::kIso);
}

void GuiApp::set_view(render::CameraView view) {
  int width = options_.width, height = options_.height;
  if (window_)
    glfwGetFramebufferSize(window_, &width, &height);
  const render::Viewport rect = view_viewport(width, height);
  const double aspect =
      rect.height > 0 ? static_cast<double>(rect.width) / rect.height : 16.0 / 9.0;
  camera_.set_view(view, frame_box_W_, aspect);
}

int GuiApp::window_width() const {
  int width = options_.width, height = options_.height;
  if (window_)
    glfwGetWindowSize(window_, &width, &height);
  return width;
}

float GuiApp::sidebar_width() const {
  return options_.hide_panels ? 0.0f : sidebar_width_for(static_cast<float>(window_width()));
}

render::Viewport GuiApp::view_viewport(int fb_width, int fb_height) const {
  // The sidebar in framebuffer pixels (they differ from screen coordinates on
  // high-density displays); the view keeps at least one pixel.
  const int width = window_width();
  const double scale = width > 0 ? static_cast<double>(fb_width) / width : 1.0;
  const int sidebar = static_cast<int>(std::lround(sidebar_width() * scale));
  return render::Viewport{0, 0, std::max(1, fb_width - sidebar), std::max(1, fb_height)};
}

void GuiApp::apply_script_events() {
  for (; script_next_ < script_.size() && script_[script_next_].frame <= frame_; ++script_next_) {
    const ScriptEvent& e = script_[script_next_];
    switch (e.kind) {
      case ScriptEventKind::MouseDrag:
        on_drag(e.dx, e.dy, e.button, e.mods);
        break;
      case ScriptEventKind::Scroll:
        on_scroll(e.dy, e.mods);
        break;
      case ScriptEventKind::MouseDown:
        on_button(e.button, true);
        break;
      case ScriptEventKind::MouseUp:
        on_button(e.button, false);
        break;
      case ScriptEventKind::KeyDown:
        on_key(e.key, true);
        break;
      case ScriptEventKind::KeyUp:
        on_key(e.key, false);
        break;
      case ScriptEventKind::PalmMove:
        input_.move(e.move_W);
        break;
      case ScriptEventKind::PalmTurn:
        input_.turn_world(e.axis_W, e.angle);
        break;
      case ScriptEventKind::Command:
        execute(Command::from_script(e));
        break;
      case ScriptEventKind::Quit:
        quit_ = true;
        break;
    }
  }
}

void GuiApp::open_live_input() {
  // A remote listener gets a fresh token, shown on stderr only.
  hand::SourceOptions o;
  o.allow_remote = options_.allow_remote;
  if (o.allow_remote)
    o.token = hand::make_session_token();
  o.X_WP_start = input_.X_WP();
  live_ = std::make_unique<LiveInput>(hand::open_sample_source(options_.input, o));
  if (!o.token.empty())
    std::fprintf(stderr, "gui: token %s\n", o.token.c_str());
  std::fprintf(stderr, "gui: live from %s\n", live_->source().describe().c_str());
}

void GuiApp::take_page_commands() {
  hand::PageLink* page = live_->page();
  if (page == nullptr)
    return;
  while (const auto command = page->next_command()) {
    // Save ends the run as closing the window does (--save-program, --save-trace).
    if (*command == hand::PageCommand::Save) {
      quit_ = true;
      page->send(page_command_answer(*command, true, "the window closes, saving as it does"));
      continue;
    }
    execute(Command(hand::page_command_name(*command)));
    page->send(*command == hand::PageCommand::Verify
                   ? verify_answer(controller_->session())
                   : page_command_answer(*command, !ui_.status_error, ui_.status));
  }
}

std::string GuiApp::trace_source() const {
  return live_ ? "vdt gui --input " + live_->source().describe() : "vdt gui (mouse and keyboard)";
}

void GuiApp::make_sample() {
  // While a selected waypoint is shown, the samples move it (hand edit), not
  // the session.
  const bool editing = hand_edit() != nullptr;
  // A trace being played feeds the session on its own clock; the operator's
  // palm and clock follow it, so live input continues where it ends.
  if (controller_->playing_trace()) {
    trace_clock_ += kFramePeriod;
    const auto divert = [this](const hand::HandSample& s) { feed_hand_edit(s); };
    const auto s = editing ? controller_->advance_trace(trace_clock_, divert)
                           : controller_->advance_trace(trace_clock_);
    if (s) {
      input_.set_time(s->t);
      if (s->valid)
        input_.set_palm(s->X_WP);
    }
    return;
  }
  // A live device: every sample that has arrived, none when none has (the
  // robot never moves on stale data); the mouse's palm follows it.
  if (live_) {
    live_->poll([&](const hand::LiveSample& s) {
      if (editing)
        feed_hand_edit(s.sample);
      else
        controller_->step(s.sample, s.line);
      if (s.sample.valid)
        input_.set_palm(s.sample.X_WP);
    });
    return;
  }
  const hand::HandSample sample = input_.next_sample();
  if (editing)
    feed_hand_edit(sample);
  else
    controller_->step(sample);
}

const workflow::HandEdit* GuiApp::hand_edit() const {
  // Only while the view shows the selected waypoint at its time.
  if (!hand_edit_ || !ui_.show_replay || !replay_ || ui_.selected != hand_edit_->index() ||
      ui_.selected >= static_cast<int>(replay_->program().waypoints.size()))
    return nullptr;
  return replay_->time() == replay_->waypoint_time(ui_.selected) ? hand_edit_.get() : nullptr;
}

void GuiApp::feed_hand_edit(const hand::HandSample& sample) {
  if (!hand_edit_)
    return;
  const std::optional<Pose5> pose = hand_edit_->step(sample);
  if (!pose)
    return;
  // Let go: the pose is the waypoint's, as one edit (select_waypoint follows).
  Command set("set_waypoint");
  set.index = hand_edit_->index();
  set.pose = *pose;
  execute(set);
  if (ui_.status_error)
    select_waypoint(set.index);  // refused: the robot back at the waypoint
}

void GuiApp::pose_hand_edit(viz::StaticState& state) {
  const workflow::HandEdit& edit = *hand_edit_;
  // The replay's cell posed where the hand has the robot: the held part
  // rides with it (sim::Cell::pose).
  const Cell& at = replay_->cell();
  if (!hand_edit_cell_)
    hand_edit_cell_.emplace(at);
  else
    hand_edit_cell_->copy_state_from(at);
  hand_edit_cell_->pose(edit.q());
  hand_edit_X_WO_.resize(state.X_WO.size());
  for (size_t k = 0; k < hand_edit_X_WO_.size(); ++k)
    hand_edit_X_WO_[k] = hand_edit_cell_->object_pose(static_cast<int>(k));
  state.X_WO = hand_edit_X_WO_;
  state.q = edit.q();
  state.hand = edit.hand();
  state.status = edit.bound()               ? viz::RobotStatus::Bound
                 : !edit.rejected().empty() ? viz::RobotStatus::Rejected
                                            : viz::RobotStatus::Free;
}

double GuiApp::timeline_time(const VerifyProblem& problem, bool physical) const {
  if (!replay_)
    return problem.t;
  const double u = physical ? problem.t : replay_->unit_time(problem.t);
  return std::clamp(u, replay_->begin(), replay_->end());
}

void GuiApp::start_replay() {
  replay_marks_t_ = -1;
  hand_edit_cell_.reset();  // it refers to the replay's robot and scene
  replay_ = std::make_unique<ProgramReplay>(controller_->program(), controller_->program_scene(),
                                            controller_->program_robot());
  // The physical run's end state at the timeline's end (its parts by name).
  if (physics_) {
    std::vector<Isometry3d> X_WO;
    for (const SceneObject& o : replay_->scene().objects)
      X_WO.push_back(physics_->end_pose(o.name));
    replay_->set_physical_end(std::move(X_WO));
  }
  ui_.show_replay = true;
}

void GuiApp::show_replay_at(double t) {
  if (!replay_)
    start_replay();
  replay_->playing = false;
  replay_->seek(t);
  ui_.show_replay = true;
}

void GuiApp::after_restart() {
  hand_edit_cell_.reset();
  replay_.reset();
  report_.reset();
  physics_.reset();
  refine_result_.reset();
  hand_edit_.reset();
  ui_.show_replay = false;
  ui_.selected = -1;
  input_.set_palm(palm_on_robot_hand(controller_->session()));
  viz::build_draw_list(controller_->session(), viz_, list_);
  frame_box_W_ = list_.bounds();
  set_view(render::CameraView::kIso);
}

void GuiApp::refresh_replay() {
  if (controller_->program().waypoints.empty()) {
    hand_edit_cell_.reset();
  replay_.reset();
    ui_.show_replay = false;
    return;
  }
  const double t = replay_ ? replay_->time() : controller_->program().waypoints.front().t;
  const bool shown = ui_.show_replay;
  start_replay();
  replay_->seek(t);
  ui_.show_replay = shown;
}

void GuiApp::select_waypoint(int index) {
  const Program& p = controller_->program();
  if (index < 0 || index >= static_cast<int>(p.waypoints.size())) {
    ui_.selected = -1;
    hand_edit_.reset();
    return;
  }
  ui_.selected = index;
  ui_.scroll_to_selected = true;
  const Waypoint& w = p.waypoints[index];
  for (int i = 0; i < 3; ++i)
    ui_.edit_position_mm[i] = static_cast<float>(m_to_mm(w.pose.p_WT[i]));
  ui_.edit_pitch_deg = static_cast<float>(rad_to_deg(w.pose.pitch));
  ui_.edit_roll_deg = static_cast<float>(rad_to_deg(w.pose.roll));
  if (!replay_)
    start_replay();
  show_replay_at(replay_->waypoint_time(index));
  // The operator's hand can take hold of the robot's there; the mouse's palm
  // is put on it (a device's palm stays where the device has it).
  const RobotModel& robot = controller_->robot();
  hand_edit_ = std::make_unique<workflow::HandEdit>(robot, index, w.q, w.opening,
                                                    controller_->session().options());
  if (!live_ && !controller_->playing_trace())
    input_.set_palm(workflow::palm_on_hand_at(robot, w.q));
}

void GuiApp::draw_view(int fb_width, int fb_height) {
  viz_.show_hand = ui_.show_hand;
  if (ui_.show_replay && replay_) {
    // The program at the replay's play head.
    const viz::ProgramInstant& at = replay_->instant();
    viz::StaticState state;
    state.q = at.q;
    state.finger_travel = at.finger_travel;
    state.X_WO = replay_->X_WO();
    state.held = at.held;
    // The collisions then, found again only when the time moved.
    if (replay_marks_t_ != replay_->time()) {
      const Cell& cell = replay_->cell();
      replay_marks_ = viz::penetrations_in(cell.world, cell.rules, at.held);
      replay_pairs_.clear();
      for (const viz::ContactMark& m : replay_marks_)
        replay_pairs_.push_back(m.pair);
      replay_marks_t_ = replay_->time();
    }
    state.contacts = replay_pairs_;
    if (hand_edit())
      pose_hand_edit(state);
    viz::build_draw_list(replay_->robot(), replay_->scene(), state, viz_, replay_frames_, list_);
  } else {
    viz::build_draw_list(controller_->session(), viz_, list_);
  }
  renderer_->render(list_, camera_.camera(), view_viewport(fb_width, fb_height), /*clear=*/false);
}

void GuiApp::write_screenshot(const std::string& path, int fb_width, int fb_height) {
  write_back_buffer_png(path, fb_width, fb_height);
}

namespace {
// Set by SIGINT / SIGTERM while run_gui runs: the run ends after the frame
// as when the window is closed (the program and the trace are saved).
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_gui_stop_signal(int) {
  g_stop_signal = 1;
}
}  // namespace

int GuiApp::run() {
  using Clock = std::chrono::steady_clock;
  Clock::time_point first_end{};
  while (!quit_ && !g_stop_signal && !glfwWindowShouldClose(window_) &&
         (options_.frames <= 0 || frame_ < options_.frames)) {
    glfwPollEvents();
    apply_script_events();

    // One hand sample per frame through the session; errors go to the status line.
    try {
      make_sample();
      // The browser's page: its commands, then the session shown as the window is.
      if (live_) {
        take_page_commands();
        live_->show(controller_->session(), controller_->recording());
      }
    } catch (const std::exception& e) {
      ui_.post_status(std::string("input: ") + e.what(), true,
                      teaching_time(*this, controller_->session().state().t));
    }
    if (replay_)
      replay_->advance(kFramePeriod);

    draw_frame();
    glfwSwapBuffers(window_);
    if (live_)
      live_->frame_shown(hand::LiveClock::now());
    ++frame_;

    // Frame rate over the frames after the first (which builds the shaders).
    const Clock::time_point now = Clock::now();
    if (frame_ == 1)
      first_end = now;
    const double seconds = std::chrono::duration<double>(now - first_end).count();
    if (frame_ > 1 && seconds > 0)
      fps_ = (frame_ - 1) / seconds;
  }
  controller_->stop_trace();
  if (!options_.save_program.empty())
    controller_->save_program(options_.save_program);
  if (options_.report_fps)
    print_fps_report();
  return 0;
}

void GuiApp::draw_frame() {
  // Panels, then the view, then the panels over it.
  int fb_width = 0, fb_height = 0;
  glfwGetFramebufferSize(window_, &fb_width, &fb_height);
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  if (!options_.hide_panels)
    draw_panels(*this);
  ImGui::Render();
  if (fb_width > 0 && fb_height > 0) {
    // One clear of the whole window to the view's background (llvmpipe
    // clears a whole framebuffer for free, a rectangle by drawing it); the
    // sidebar draws its own background over its part.
    const render::Rgba& background = renderer_->options().background;
    glClearColor(background.r, background.g, background.b, 1.0f);
    glClearDepth(1.0);
    glDisable(GL_SCISSOR_TEST);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    draw_view(fb_width, fb_height);
    glViewport(0, 0, fb_width, fb_height);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    const bool last = quit_ || (options_.frames > 0 && frame_ + 1 == options_.frames);
    if (last && !options_.screenshot.empty())
      write_screenshot(options_.screenshot, fb_width, fb_height);
    if (!pending_screenshot_.empty()) {
      try {
        write_screenshot(pending_screenshot_, fb_width, fb_height);
      } catch (const std::exception& e) {
        ui_.post_status(std::string("screenshot: ") + e.what(), true,
                        teaching_time(*this, controller_->session().state().t));
      }
      pending_screenshot_.clear();
    }
  }
}

void GuiApp::print_fps_report() const {
  const char* gl_renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const TeachCounters& counters = controller_->session().counters();
  const int rejected_goals = counters.out_of_reach + counters.joint_limit + counters.contact;
  nlohmann::ordered_json out = {{"frames", frame_},
                                {"mean_fps", std::round(fps_ * 100) / 100},
                                {"width", options_.width},
                                {"height", options_.height},
                                {"scene", options_.scene},
                                {"gl_renderer", gl_renderer ? gl_renderer : ""},
                                {"samples", controller_->session().counters().samples},
                                {"rejected_goals", rejected_goals},
                                {"waypoints", controller_->program().waypoints.size()}};
  if (live_) {
    // The live input's figures (the sidebar's), latencies in ms.
    const LiveStatus st = live_->status();
    const auto ms = [](double s) { return std::round(s * 1e6) / 1e3; };
    out["live"] = {
        {"source", st.source},
        {"received", st.counts.received},
        {"used", st.counts.used},
        {"dropped", st.counts.drops.total()},
        {"latency_state_ms", {{"median", ms(st.to_state.median)}, {"p99", ms(st.to_state.p99)}}},
        {"latency_screen_ms", {{"median", ms(st.to_frame.median)}, {"p99", ms(st.to_frame.p99)}}}};
  }
  std::cout << out.dump() << std::endl;
}

int run_gui(const GuiOptions& options) {
  GuiApp app(options);
  // SIGINT / SIGTERM end the run like closing the window, for this run only.
  g_stop_signal = 0;
  struct sigaction action {
  }, old_int{}, old_term{};
  action.sa_handler = on_gui_stop_signal;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, &old_int);
  ::sigaction(SIGTERM, &action, &old_term);
  const int code = app.run();
  ::sigaction(SIGINT, &old_int, nullptr);
  ::sigaction(SIGTERM, &old_term, nullptr);
  return code;
}

}  // namespace vdt::gui
