#pragma once
/// vdt gui: a GLFW window (OpenGL 3.3 core) in which a person teaches the
/// robot directly with the mouse and keyboard, drawn by the shared renderer
/// with Dear ImGui panels on top. A thin client: the panels read the session's
/// state and issue commands to TeachController; the libraries do the work.

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "live_input.hpp"
#include "operator_input.hpp"
#include "orbit_camera.hpp"
#include "program_replay.hpp"
#include "script.hpp"
#include "teach_controller.hpp"
#include "vdt/render/draw_list.hpp"
#include "vdt/render/renderer.hpp"
#include "vdt/viz/problem_marks.hpp"
#include "vdt/viz/scene_draw.hpp"
#include "vdt/workflow/hand_edit.hpp"

struct GLFWwindow;

namespace vdt::gui {

/// Settings of a run (the `vdt gui` options).
struct GuiOptions {
  std::string scene = "scenes/pick_and_place.json";  ///< scene file
  int frames = 0;              ///< frames to render, then exit; 0: until the window closes
  std::string screenshot;      ///< PNG of the last frame when set
  std::string script;          ///< JSON Lines of timed input events when set
  bool report_fps = false;     ///< print {"frames", "seconds", "mean_fps", ...} on stdout at exit
  std::string save_program;    ///< save the program here at exit when set
  std::string trace;           ///< record the live input to this trace file when set
  std::string input;           ///< live device URI (hand::open_sample_source) when set
  bool allow_remote = false;   ///< let --input listen on a non-loopback address (with a token)
  int width = 1280;            ///< window width [pixels]
  int height = 720;            ///< window height [pixels]
  int msaa_samples = 1;        ///< window multisampling; 1: none (llvmpipe)
  int shadow_map_size = 1024;  ///< key-light shadow map side [texels]; 0: no shadows
  std::string camera = "iso";  ///< initial view: front | side | top | iso
  bool hide_panels = false;    ///< no ImGui panels (the bare view)
};

/// A command of the panels (and of scripts), see docs/gui.md.
struct Command {
  Command(std::string name_, std::string path_ = "", std::string format_ = "movemaster",
          double tolerance_mm_ = 1.0, double tolerance_deg_ = 1.0)
      : name(std::move(name_)),
        path(std::move(path_)),
        format(std::move(format_)),
        tolerance_mm(tolerance_mm_),
        tolerance_deg(tolerance_deg_) {}
  /// The command of a script's "command" event.
  static Command from_script(const ScriptEvent& e);

  std::string name;                   ///< one of kCommands
  std::string path;                   ///< file to read or write
  std::string format = "movemaster";  ///< export: movemaster | csv | json
  double tolerance_mm = 1.0;          ///< refine [mm]
  double tolerance_deg = 1.0;         ///< refine [deg]
  int index = -1;                     ///< waypoint commands: the waypoint (0-based)
  int event_index = -1;               ///< move_event: the gripper event
  Pose5 pose;                         ///< set_waypoint: TCP [m], pitch, roll [rad]
  double time = 0;                    ///< scrub: program time [s]
  std::string tab;                    ///< tab: robot | program | help
  std::string motion;                 ///< set_motion: joint | straight
  bool on = false;                    ///< physics: on or off
  GripForce grip{};                   ///< grip: the force GP sets
};

/// The sidebar's tabs.
enum class Tab { Robot, Program, Help };

/// Lines the status history keeps (the footer shows them, scrollable).
inline constexpr size_t kStatusHistoryLines = 20;

/// One line of the status history: a command's outcome or an error.
struct StatusLine {
  std::string text;
  bool error = false;
  double t = 0;  ///< when, from the start of teaching [s]
};

/// Settings of the panels that are the UI's own (not the model's).
struct UiState {
  /// Sets the status line and appends it to the history (the last
  /// kStatusHistoryLines kept).
  void post_status(std::string text, bool error, double t);

  bool show_hand = true;
  bool show_replay = false;  ///< the view shows the replayed program, not the session
  char program_path[512] = "program.json";
  char export_path[512] = "program.txt";
  char scene_path[512] = "";
  char trace_path[512] = "gui.trace.jsonl";
  int export_format = 0;  ///< 0 movemaster, 1 csv, 2 json
  float tolerance_mm = 1.0f;
  float tolerance_deg = 1.0f;
  char session_path[512] = "session.vdt-session.json";
  std::string status;  ///< last command's outcome, one line
  bool status_error = false;
  std::deque<StatusLine> status_history;  ///< the last lines, oldest first
  bool status_scroll = false;             ///< the footer scrolls to the newest on the next frame
  std::optional<Tab> select_tab;          ///< a tab to bring forward on the next frame
  int selected = -1;                      ///< selected waypoint, -1 none
  bool scroll_to_selected = false;        ///< the list scrolls to it on the next frame
  float edit_position_mm[3] = {0, 0, 0};  ///< the selected waypoint's pose as typed
  float edit_pitch_deg = 0;
  float edit_roll_deg = 0;
  bool show_plots = true;  ///< joints and opening plotted under the timeline
  bool physics = false;    ///< verify also simulates with weight and friction
  int grip[3] = {10, 6, 3};  ///< GP s, r, t as typed (t in 0.1 s)
};

/// The application: window, renderer, input, controller and panels.
class GuiApp {
 public:
  explicit GuiApp(const GuiOptions& options);
  ~GuiApp();
  GuiApp(const GuiApp&) = delete;
  GuiApp& operator=(const GuiApp&) = delete;

  /// Runs the frame loop; returns the exit code (0).
  int run();

  // Input, from the GLFW callbacks and from scripts alike.
  void on_drag(double dx, double dy, MouseButton button, const Modifiers& mods);
  void on_scroll(double notches, const Modifiers& mods);
  void on_button(MouseButton button, bool down);
  void on_key(const std::string& key, bool down);
  /// Runs a panel command; errors become the status line (never thrown).
  void execute(const Command& command);

  // What the panels read.
  const TeachController& controller() const { return *controller_; }
  const OperatorInput& input() const { return input_; }
  const OrbitCamera& camera() const { return camera_; }
  const std::optional<VerifyReport>& report() const { return report_; }
  const std::optional<RefineResult>& refine_result() const { return refine_result_; }
  /// The last verification's physical run (with the physics switch on).
  const std::optional<physics::PhysicsResult>& physics_result() const { return physics_; }
  /// Where a problem of the report lies on the timeline [s]: the replay's
  /// problems at the unit's time of their program time, the physical run's
  /// at their simulated time (the unit's timing too), within the timeline.
  double timeline_time(const VerifyProblem& problem, bool physical) const;
  /// The selected waypoint being moved by the operator's hand (the view shows
  /// it at its time), or null.
  const workflow::HandEdit* hand_edit() const;
  ProgramReplay* replay() { return replay_ ? replay_.get() : nullptr; }
  /// The parts penetrating each other at the replay's time (outlined in the
  /// view, their contact region ringed by the panels).
  const std::vector<viz::ContactMark>& replay_marks() const { return replay_marks_; }
  /// The live device driving the hand (--input), or null.
  const LiveInput* live() const { return live_.get(); }
  UiState& ui() { return ui_; }
  /// What the view drew in the last frame.
  const render::DrawList& view_list() const { return list_; }
  double fps() const { return fps_; }
  /// Width of the panels' sidebar at the window's right edge [screen
  /// coordinates]; 0 with --hide-panels. The view is the rest of the window.
  float sidebar_width() const;
  long frame() const { return frame_; }
  /// Seeks the replay to a time and shows it (a click on a problem).
  void show_replay_at(double t);
  /// Selects waypoint `index` (-1: none): the view shows the robot there and
  /// the pose fields take its pose.
  void select_waypoint(int index);

  friend struct Commands;  // commands.cpp: one handler per kCommands entry

 private:
  struct MouseState;
  void apply_script_events();
  void make_sample();
  /// One sample to the selected waypoint's hand edit; when the hold ends,
  /// the waypoint takes the pose (one edit, refused like a numeric one).
  void feed_hand_edit(const hand::HandSample& sample);
  /// The robot drawn where the hand edit has it (the held part with it).
  void pose_hand_edit(viz::StaticState& state);
  void open_live_input();
  /// The page's commands (the browser's record, stop, undo, verify, save),
  /// done as the window's own and answered on the page.
  void take_page_commands();
  /// What a recorded trace's header names as its source.
  std::string trace_source() const;
  /// The window's width [screen coordinates] (the option's before it opens).
  int window_width() const;
  /// The view's rectangle of the framebuffer: the window left of the sidebar.
  render::Viewport view_viewport(int fb_width, int fb_height) const;
  void draw_view(int fb_width, int fb_height);
  /// One frame: the panels, the view under them, the screenshots due.
  void draw_frame();
  /// The --report-fps line on stdout.
  void print_fps_report() const;
  void write_screenshot(const std::string& path, int fb_width, int fb_height);
  void set_view(render::CameraView view);
  void start_replay();
  /// After the session started over (another scene or session): no replay,
  /// report or refinement; the palm on the robot's hand; the view framed.
  void after_restart();
  /// The replay of the program as it stands now, at the same time (after an edit).
  void refresh_replay();
  void install_callbacks();

  GuiOptions options_;
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<render::Renderer> renderer_;
  std::unique_ptr<TeachController> controller_;
  OperatorInput input_;
  OrbitCamera camera_;
  Eigen::AlignedBox3d frame_box_W_;  // what the named views frame
  viz::VizOptions viz_;
  render::DrawList list_;
  RobotFrames replay_frames_;
  std::unique_ptr<ProgramReplay> replay_;
  std::vector<viz::ContactMark> replay_marks_;  // at replay_marks_t_
  std::vector<ContactPair> replay_pairs_;
  double replay_marks_t_ = -1;
  std::unique_ptr<LiveInput> live_;
  std::optional<VerifyReport> report_;
  std::optional<RefineResult> refine_result_;
  std::optional<physics::PhysicsResult> physics_;
  std::unique_ptr<workflow::HandEdit> hand_edit_;
  std::optional<Cell> hand_edit_cell_;  // the replay's cell while the hand edit moves the robot
  std::vector<Isometry3d> hand_edit_X_WO_;  // the parts where that cell has them
  std::vector<ScriptEvent> script_;
  size_t script_next_ = 0;
  double trace_clock_ = 0;  // trace playback clock [s]
  UiState ui_;
  std::unique_ptr<MouseState> mouse_;
  long frame_ = 0;
  double fps_ = 0;
  bool quit_ = false;
  std::string pending_screenshot_;
};

/// Opens the window and runs; returns the exit code. Throws InputError for a
/// bad scene or script, std::runtime_error when no window can be opened.
int run_gui(const GuiOptions& options);

/// Whether the command `name` has a handler (every kCommands entry must).
bool has_command_handler(const std::string& name);

/// Draws the ImGui panels (panels.cpp).
void draw_panels(GuiApp& app);
/// The Program tab's waypoint list and editor, and its timeline with the
/// plots (program_panel.cpp).
void program_editor(GuiApp& app);
void timeline_panel(GuiApp& app);

/// A session or program time [s] as the user reads it: from the start of
/// teaching (the session's first sample, or the program's first waypoint
/// when it is earlier: a program opened from a file), not on a device's clock.
double teaching_time(const GuiApp& app, double t);

/// The sidebar's width for a window `window_width` wide [screen coordinates]:
/// a third of it, within [300, 420].
float sidebar_width_for(float window_width);

}  // namespace vdt::gui
