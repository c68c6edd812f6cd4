#pragma once
/// Scripted input for tests and demos: a JSON Lines file of timed events
/// (docs/gui.md, "Script format"), each applied at the start of a frame
/// exactly as the mouse or keyboard would be. Files hold pixels, wheel
/// notches, millimetres and degrees; a ScriptEvent holds metres and radians.

#include <string>
#include <vector>

#include "vdt/core/pose.hpp"

namespace vdt::gui {

/// Keyboard modifiers held during a mouse event.
struct Modifiers {
  bool shift = false;
  bool ctrl = false;
  bool alt = false;
};

/// Mouse buttons.
enum class MouseButton { Left, Right, Middle };

/// What an event does.
enum class ScriptEventKind {
  MouseDrag,  ///< the mouse moves by (dx, dy) pixels with `button` held and `mods`
  Scroll,     ///< the wheel turns by dy notches (positive: forward) with `mods`
  MouseDown,  ///< `button` pressed
  MouseUp,    ///< `button` released
  KeyDown,    ///< `key` pressed
  KeyUp,      ///< `key` released
  PalmMove,   ///< the palm moves by move_W in the world
  PalmTurn,   ///< the palm turns by `angle` about the world axis axis_W
  Command,    ///< a panel command (`command`, with `path`, `format`, tolerances)
  Quit,       ///< end the run after this frame
};

/// One event, applied at the start of frame `frame` (0-based), before that
/// frame's hand sample is made.
struct ScriptEvent {
  int frame = 0;
  ScriptEventKind kind = ScriptEventKind::Quit;
  MouseButton button = MouseButton::Left;  ///< mouse_drag, mouse_down, mouse_up
  Modifiers mods;                          ///< mouse_drag, scroll
  double dx = 0;                           ///< mouse_drag [pixels]
  double dy = 0;                           ///< mouse_drag [pixels], scroll [notches]
  std::string key;                         ///< key_down / key_up: a name of kKeyNames
  Vector3d move_W = Vector3d::Zero();      ///< palm_move [m]
  Vector3d axis_W = Vector3d::UnitZ();     ///< palm_turn axis (unit) in W
  double angle = 0;                        ///< palm_turn [rad]
  std::string command;                     ///< command: a name of kCommandNames
  std::string path;                        ///< command: file to read or write
  std::string format;                      ///< command "export": movemaster | csv | json
  double tolerance_mm = 1.0;               ///< command "refine" [mm]
  double tolerance_deg = 1.0;              ///< command "refine" [deg]
};

/// Keys a script may press: the teaching keys and the view keys.
inline const std::vector<std::string> kKeyNames = {"space", "c", "o", "h", "1", "2", "3", "4"};
/// Commands of the panels a script may run (docs/gui.md).
inline const std::vector<std::string> kCommandNames = {
    "record",       "stop",   "undo",        "refine",     "verify",     "save_program",
    "load_program", "export", "trace_start", "trace_stop", "play_trace", "screenshot",
    "replay",       "live",   "open_scene",  "save_scene"};

/// Reads a script from its text; `name` names it in messages. A line is one
/// JSON object with "frame" (>= 0) and "event"; blank lines and lines starting
/// with '#' are skipped. A mouse_drag, palm_move or palm_turn with "frames": n
/// > 1 is spread evenly over frames frame .. frame + n - 1. The result is
/// sorted by frame, keeping the file order within a frame. Throws InputError
/// naming the line and the field for bad JSON, unknown events, keys,
/// commands or fields, and bad numbers.
std::vector<ScriptEvent> parse_script(const std::string& text, const std::string& name);

/// Reads a script file (parse_script); throws InputError when it cannot be read.
std::vector<ScriptEvent> load_script(const std::string& path);

}  // namespace vdt::gui
