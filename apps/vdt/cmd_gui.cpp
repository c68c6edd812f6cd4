// vdt gui: the teaching window. Opens a GLFW window in which the mouse and
// keyboard drive the operator's palm; scriptable for tests and demos.

#include <memory>

#include "cli_util.hpp"
#include "commands.hpp"
#include "gui_app.hpp"
#include "vdt/core/error.hpp"
#include "vdt/core/file_rules.hpp"

namespace vdt::cli {

void add_gui_commands(CLI::App& app) {
  auto o = std::make_shared<gui::GuiOptions>();
  auto size = std::make_shared<std::string>("1280x720");
  CLI::App* cmd = app.add_subcommand(
      "gui",
      "Teach the robot directly in a window (OpenGL 3.3, needs a display; under CI use\n"
      "xvfb-run -a). The mouse moves the operator's palm (left-drag in the view plane, wheel\n"
      "in depth, Shift+drag turns it), Space or the right button grasps, C / O close and open\n"
      "the gripper; Alt+left- or right-drag orbits, middle-drag pans, Ctrl+wheel zooms, keys\n"
      "1-4 jump to front / side / top / iso, H shows or hides the hand. Each frame is one\n"
      "hand sample 1/60 s after the last (a simulated clock), through the teaching session\n"
      "with the One Euro filter on. Panels, in a sidebar at the window's right edge: the robot's\n"
      "state, recording, and tabs Robot (joints, TCP, teaching state, view) and Program\n"
      "(waypoints, refine, verify with replay, export, files, traces). docs/gui.md has the\n"
      "controls and the --script format.");
  cmd->add_option("--scene", o->scene, "Scene file (JSON, format vdt-scene)")
      ->capture_default_str();
  cmd->add_option(
         "--frames", o->frames,
         "Render this many frames, then exit (default: until closed, or SIGINT / SIGTERM,\n"
         "which end the run as closing the window does)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--screenshot", o->screenshot, "Write the last frame (with --frames) as a PNG");
  cmd->add_option("--script", o->script, "Timed input events (JSON Lines, see docs/gui.md)");
  cmd->add_flag(
      "--report-fps", o->report_fps,
      "At exit print {\"frames\", \"mean_fps\", \"width\", \"height\", ...} as JSON on stdout");
  cmd->add_option("--save-program", o->save_program, "Save the program (vdt-program) at exit");
  cmd->add_option("--trace,--save-trace", o->trace,
                  "Record the live input to this hand-sensor trace (vdt-hand-trace); with --input "
                  "each sample's line as received, so the file teaches again the same program; "
                  "it grows as FILE.partial (renamed at the end), and a FILE.partial left by a "
                  "killed session is kept (the run refuses)");
  cmd->add_option("--input", o->input,
                  "Drive the hand live from a device instead of the mouse: udp://HOST:PORT,\n"
                  "trace:FILE[?rate=R], spacemouse[?translation=MM_S&rotation=DEG_S] or\n"
                  "browser[:[HOST:]PORT][?scale=S&offset=X,Y,Z&distance=MM&replay=DIR\n"
                  "&cert=PEM&key=PEM] (a webcam or headset page, https with cert and key;\n"
                  "its URL is printed on stderr) (docs/hand.md);\n"
                  "the sidebar shows its rate, drops and latency");
  cmd->add_flag("--allow-remote", o->allow_remote,
                "With --input udp:// or browser: allow a non-loopback address; only samples (or "
                "page requests) carrying the token printed on stderr are then used");
  cmd->add_option("--size", *size, "Window size WIDTHxHEIGHT [pixels]")->capture_default_str();
  cmd->add_option("--camera", o->camera, "Initial view: front | side | top | iso")
      ->capture_default_str();
  cmd->add_option("--shadow-map", o->shadow_map_size,
                  "Shadow map side [texels]; 0 turns shadows off")
      ->capture_default_str()
      ->check(CLI::Range(0, 8192));
  cmd->add_option("--msaa", o->msaa_samples,
                  "Window multisampling (1: none, for software rendering)")
      ->capture_default_str()
      ->check(CLI::Range(1, 16));
  cmd->add_flag("--hide-panels", o->hide_panels, "Only the view, no panels");
  set_action(cmd, [o, size]() {
    // "WxH" within [16, 8192] each.
    const std::string& s = *size;
    const size_t x = s.find_first_of("xX");
    const auto side = [&](const std::string& part) {
      if (part.empty() || part.size() > 5 ||
          part.find_first_not_of("0123456789") != std::string::npos || std::stoi(part) < 16 ||
          std::stoi(part) > 8192)
        throw InputError({"", 0, "--size"},
                         "\"" + s + "\": expected WIDTHxHEIGHT, each 16..8192 pixels");
      return std::stoi(part);
    };
    if (x == std::string::npos)
      side("");
    o->width = side(s.substr(0, x));
    o->height = side(s.substr(x + 1));
    // The window is an editor: saving a session over the file it opened is
    // what Save means (the options were checked by refuse_outputs_over_inputs).
    forget_inputs();
    return gui::run_gui(*o);
  });
}

}  // namespace vdt::cli
