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
#include "vdt/render/renderer.hpp"
#include "vdt/sim/task.hpp"
#include "vdt/verify/verify.hpp"
#include "vdt/viz/problem_marks.hpp"
#include "vdt/viz/program_state.hpp"
#include "vdt/viz/scene_draw.hpp"

namespace vdt::cli {

namespace {

/// Largest image side accepted [pixels].
constexpr int kMaxImageSide = 8192;

struct RenderCliOptions {
  std::string scene, program, camera = "iso", size = "1280x720", out;
  std::string time;  ///< --time: seconds, "end" or "problem:N"; empty: the first waypoint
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

// The program time --time names: seconds, "end" (the last waypoint) or
// "problem:N" (the N-th problem of the program's verification, 1-based).
double resolve_time(const std::string& text, const Task& task, const Scene& scene) {
  const auto& w = task.program.waypoints;
  if (text.empty())
    return w.empty() ? 0.0 : w.front().t;
  if (text == "end")
    return w.empty() ? 0.0 : w.back().t;
  const std::string prefix = "problem:";
  if (text.rfind(prefix, 0) == 0) {
    const std::string n_text = text.substr(prefix.size());
    const bool digits = !n_text.empty() && n_text.size() <= 6 &&
                        n_text.find_first_not_of("0123456789") == std::string::npos;
    const VerifyReport report = verify_program(task.program, scene, task.robot);
    const int n = digits ? std::stoi(n_text) : 0;
    if (n < 1 || static_cast<size_t>(n) > report.problems.size())
      throw InputError({"", 0, "--time"},
                       "\"" + text + "\": the verification of the program reports " +
                           std::to_string(report.problems.size()) + " problem(s); N counts from 1");
    return report.problems[static_cast<size_t>(n - 1)].t;
  }
  size_t used = 0;
  double t = 0;
  try {
    t = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(t))
    throw InputError({"", 0, "--time"},
                     "\"" + text + "\": expected seconds, \"end\" or \"problem:N\"");
  return t;
}

// The state to draw: the scene's start, or the program at its time, with the
// parts that penetrate each other then.
struct RenderState {
  viz::StaticState state;
  std::vector<Isometry3d> X_WO;
  std::vector<viz::ContactMark> marks;
  std::vector<ContactPair> pairs;
  double time_s = 0;
};

void pose_program(const Task& task, const Scene& scene, const std::string& time, RenderState& r) {
  r.time_s = resolve_time(time, task, scene);
  const viz::ProgramInstant at =
      viz::program_state_at(task.robot, task.program, scene, r.time_s, r.X_WO);
  r.state.q = at.q;
  r.state.finger_travel = at.finger_travel;
  r.state.held = at.held;
  r.state.X_WO = r.X_WO;
  // Collisions then: both parts outlined, the region marked on the picture.
  r.marks = viz::penetrations_at(task.robot, scene, at.q, at.finger_travel, r.X_WO, at.held);
  for (const viz::ContactMark& m : r.marks)
    r.pairs.push_back(m.pair);
  r.state.contacts = r.pairs;
}

nlohmann::ordered_json marks_json(const std::vector<viz::ContactMark>& marks) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const viz::ContactMark& m : marks)
    out.push_back({{"parts", {m.part_a, m.part_b}},
                   {"depth_mm", tidy(m_to_mm(m.depth))},
                   {"position", mm_json(m.p_W)}});
  return out;
}

int run_render(const RenderCliOptions& o) {
  // Arguments first, so a bad size fails before any file is read.
  const auto [width, height] = parse_size(o.size);
  if (!o.time.empty() && o.program.empty())
    throw InputError({"", 0, "--time"}, "--time needs --program");
  const Scene scene = load_scene(o.scene);

  // The program with its robot, loaded and checked by sim's Task.
  std::optional<Task> task;
  if (!o.program.empty())
    task = load_task(o.program, o.scene);
  const RobotModel robot = task ? task->robot : load_scene_robot(scene);
  RenderState r;
  if (task) {
    pose_program(*task, scene, o.time, r);
  } else {
    r.state.q = scene.initial_joints;
    r.state.finger_travel = {0.5 * robot.max_opening, 0.5 * robot.max_opening};
  }

  // The draw list, with the operator's hand resting on the robot's hand.
  viz::VizOptions options;
  options.show_hand = !o.hide_hand;
  RobotFrames frames;
  frames.resize(robot);
  forward_kinematics(robot, r.state.q, r.state.finger_travel, frames);
  const hand::HandPose hand = viz::hand_on_robot(robot, frames);
  r.state.hand = &hand;
  render::DrawList list;
  viz::build_draw_list(robot, scene, r.state, options, frames, list);

  // Camera framed on what is drawn (not the table), then render, mark and write.
  const render::Camera camera =
      render::parse_camera(o.camera, list.bounds(), static_cast<double>(width) / height);
  render::HeadlessContext context;
  render::Renderer renderer;
  render::Image image = renderer.render_to_image(list, camera, width, height);
  for (const viz::ContactMark& m : r.marks)
    viz::mark_contact(image, camera, m.p_W);
  render::write_png(o.out, image);

  nlohmann::ordered_json out = {{"output", o.out},
                                {"width", width},
                                {"height", height},
                                {"camera",
                                 {{"view", o.camera},
                                  {"eye", mm_json(camera.eye)},
                                  {"target", mm_json(camera.target)},
                                  {"fov_y", tidy(rad_to_deg(camera.fov_y))}}}};
  if (task) {
    out["time"] = tidy(r.time_s);
    out["collisions"] = marks_json(r.marks);
  }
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
      "\"target\" [mm], \"fov_y\" [deg]}} (and with --program \"time\" [s] and \"collisions\":\n"
      "[{\"parts\", \"depth_mm\", \"position\" [mm]}], the parts penetrating each other then,\n"
      "both outlined and their contact region ringed in pink). Exit 2 for a bad --size,\n"
      "--camera or --time, or a bad file.");
  cmd->add_option("--scene", o->scene, "Scene file (JSON, format vdt-scene)")->required();
  cmd->add_option("--program", o->program, "Taught program (JSON, format vdt-program)");
  cmd->add_option("--time", o->time,
                  "Time in the program [s], within its first and last waypoint (default: the "
                  "first); \"end\": the last; \"problem:N\": the time of the N-th problem "
                  "(1-based) that verification of the program reports");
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
