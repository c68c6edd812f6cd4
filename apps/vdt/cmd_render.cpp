// vdt render: a picture of a scene, at its start or at a time of a taught
// program, rendered headless to a PNG.

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "cli_util.hpp"
#include "commands.hpp"
#include "vdt/core/error.hpp"
#include "vdt/core/units.hpp"
#include "vdt/program/program_io.hpp"
#include "vdt/render/renderer.hpp"
#include "vdt/viz/program_state.hpp"
#include "vdt/viz/scene_draw.hpp"

namespace vdt::cli {

namespace {

/// Largest image side accepted [pixels].
constexpr int kMaxImageSide = 8192;

struct RenderCliOptions {
  std::string scene, program, camera = "iso", size = "1280x720", out;
  std::optional<double> time_s;
  bool hide_hand = false;
};

// "WxH" with 1 <= W, H <= kMaxImageSide.
std::pair<int, int> parse_size(const std::string& text) {
  const auto fail = [&](const std::string& why) {
    throw InputError({"", 0, "--size"}, "\"" + text + "\": " + why);
  };
  const size_t x = text.find_first_of("xX");
  if (x == std::string::npos)
    fail("expected WIDTHxHEIGHT in pixels, e.g. 1280x720");
  const auto side = [&](const std::string& part, const char* what) {
    if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos)
      fail(std::string(what) + " \"" + part + "\" is not a positive whole number");
    if (part.size() > 6 || std::stoi(part) < 1 || std::stoi(part) > kMaxImageSide)
      fail(std::string(what) + " " + part + " outside [1, " + std::to_string(kMaxImageSide) + "]");
    return std::stoi(part);
  };
  return {side(text.substr(0, x), "width"), side(text.substr(x + 1), "height")};
}

nlohmann::ordered_json mm_json(const Vector3d& p) {
  return {tidy(m_to_mm(p.x())), tidy(m_to_mm(p.y())), tidy(m_to_mm(p.z()))};
}

int run_render(const RenderCliOptions& o) {
  // Arguments first, so a bad size fails before any file is read.
  const auto [width, height] = parse_size(o.size);
  if (o.time_s && o.program.empty())
    throw InputError({"", 0, "--time"}, "--time needs --program");
  const Scene scene = load_scene(o.scene);

  // The state: the scene's start, or the program at --time (default: its start).
  std::optional<Program> program;
  if (!o.program.empty())
    program = load_program(o.program);
  const RobotModel robot = program ? load_program_robot(*program) : load_scene_robot(scene);
  viz::StaticState state;
  std::vector<Isometry3d> X_WO;
  double time_s = 0;
  if (program) {
    time_s =
        o.time_s ? *o.time_s : (program->waypoints.empty() ? 0.0 : program->waypoints.front().t);
    const viz::ProgramInstant at = viz::program_state_at(robot, *program, scene, time_s, X_WO);
    state.q = at.q;
    state.finger_travel = at.finger_travel;
    state.held = at.held;
    state.X_WO = X_WO;
  } else {
    state.q = scene.initial_joints;
    state.finger_travel = {0.5 * robot.max_opening, 0.5 * robot.max_opening};
  }

  // The draw list, with the operator's hand resting on the robot's hand.
  viz::VizOptions options;
  options.show_hand = !o.hide_hand;
  RobotFrames frames;
  frames.resize(robot);
  forward_kinematics(robot, state.q, state.finger_travel, frames);
  const hand::HandPose hand = viz::hand_on_robot(robot, frames);
  state.hand = &hand;
  render::DrawList list;
  viz::build_draw_list(robot, scene, state, options, frames, list);

  // Camera framed on what is drawn (not the table), then render and write.
  const render::Camera camera =
      render::parse_camera(o.camera, list.bounds(), static_cast<double>(width) / height);
  render::HeadlessContext context;
  render::Renderer renderer;
  const render::Image image = renderer.render_to_image(list, camera, width, height);
  render::write_png(o.out, image);

  nlohmann::ordered_json out = {{"output", o.out},
                                {"width", width},
                                {"height", height},
                                {"camera",
                                 {{"view", o.camera},
                                  {"eye", mm_json(camera.eye)},
                                  {"target", mm_json(camera.target)},
                                  {"fov_y", tidy(rad_to_deg(camera.fov_y))}}}};
  if (program)
    out["time"] = tidy(time_s);
  print_json(out);
  return kExitOk;
}

}  // namespace

void add_render_commands(CLI::App& app) {
  auto o = std::make_shared<RenderCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Render a scene headless (OpenGL through EGL, no display needed) to a PNG: the table,\n"
      "the robot, the objects, auxiliary lines, the grasp zone and the operator's hand holding\n"
      "on the robot's hand. Without --program: the scene's initial state, gripper open. With\n"
      "--program: the robot at --time, joints and opening interpolated linearly between the\n"
      "waypoints around it; a held object rides with the gripper from the waypoint that grasped\n"
      "it and stays where it was left (no settling or physics), the other objects are as in\n"
      "the scene. Prints {\"output\", \"width\", \"height\", \"camera\": {\"view\", \"eye\",\n"
      "\"target\" [mm], \"fov_y\" [deg]}} (and \"time\" [s] with --program). Exit 2 for a bad\n"
      "--size, --camera or --time, or a bad file.");
  cmd->add_option("--scene", o->scene, "Scene file (JSON, format vdt-scene)")->required();
  cmd->add_option("--program", o->program, "Taught program (JSON, format vdt-program)");
  cmd->add_option(
      "--time", o->time_s,
      "Time in the program [s], within its first and last waypoint (default: the first)");
  cmd->add_option(
         "--camera", o->camera,
         "front | side | top | iso, framed on the robot and objects, or the eye and target "
         "\"x,y,z,tx,ty,tz\" [mm]")
      ->capture_default_str();
  cmd->add_option("--size", o->size, "Image size WIDTHxHEIGHT [pixels]")->capture_default_str();
  cmd->add_flag("--hide-hand", o->hide_hand, "Do not draw the operator's hand");
  cmd->add_option("--out,-o", o->out, "PNG file to write")->required();
  set_action(cmd, [o]() { return run_render(*o); });
}

}  // namespace vdt::cli
