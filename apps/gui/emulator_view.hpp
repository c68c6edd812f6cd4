#pragma once
/// The drive-unit emulator's window (`vdt drive-unit --gui`): the emulated
/// arm, its gripper and the scene's parts drawn live from the simulated cell
/// with the teaching window's draw lists (viz) and renderer (render), in a
/// small GLFW + Dear ImGui loop that the emulator calls between commands and
/// during motions. It shows; it owns no emulator state.

#include <memory>
#include <string>

#include "vdt/sim/cell.hpp"

struct GLFWwindow;

namespace vdt::gui {

/// Options of the emulator's window.
struct EmulatorViewOptions {
  int width = 1024;              ///< window width [pixels]
  int height = 720;              ///< window height [pixels]
  std::string camera = "front";  ///< a named view (front, side, top, iso) framed on the scene
  int shadow_map_size = 1024;    ///< key light's depth map [texels]; 0 disables shadows
};

/// What the status panel shows beside the arm.
struct EmulatorStatus {
  std::string port;          ///< the pseudo-terminal
  std::string last_command;  ///< the last command received
  int error = 0;             ///< 0, or 2 in error mode (as ER answers)
  long commands = 0;         ///< commands received so far
  double time_s = 0;         ///< simulated time [s]
};

/// An open window showing a cell. Throws vdt::EnvironmentError when no window
/// with an OpenGL 3.3 core context can be opened (no display).
class EmulatorView {
 public:
  EmulatorView(const Cell& cell, const EmulatorViewOptions& options);
  ~EmulatorView();
  EmulatorView(const EmulatorView&) = delete;
  EmulatorView& operator=(const EmulatorView&) = delete;

  /// Draws one frame of the cell as it is now, with `status` in a panel, and
  /// handles the window's events; with `screenshot`, also writes the frame
  /// to that PNG. Returns false once the window was closed.
  bool draw(const EmulatorStatus& status, const std::string& screenshot = "");

 private:
  struct Gl;
  void write_back_buffer(const std::string& path, int width, int height);
  const Cell& cell_;
  EmulatorViewOptions options_;
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<Gl> gl_;
};

}  // namespace vdt::gui
