#pragma once
/// Import of a drive-unit program (MOVEMASTER command text, docs/movemaster.md)
/// by running it on the drive unit's state machine (drive_unit.hpp): every
/// motion the unit makes becomes a waypoint, GC / GO gripper events; stored
/// programs (numbered lines) run as the unit runs them.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vdt/program/program.hpp"

namespace vdt {

/// Options of import_movemaster.
struct ImportOptions {
  std::string robot = "rv-m1";  ///< robot description: a name or a path
  double tool_length = -1;      ///< [m] assumed until the first TL; <= 0: the description's
  nlohmann::json scene;         ///< embedded in the program as-is; null for none
  std::string source;           ///< recorded as Program::source
  long max_steps = 100000;      ///< stored-program lines one RN may run
  std::vector<int> inputs;      ///< successive values of the input port (ID / IN / TB)
  std::vector<std::string>* log = nullptr;  ///< when set, receives "line N: ..." notes (outputs)
};

/// Parses and runs drive-unit commands (the language of docs/movemaster.md).
/// Numbered lines are stored and run by RN, or once at the end of the file
/// when no RN came. NT sets the joints to the mechanical origin without a
/// waypoint (the program starts at its first motion); every other motion
/// appends one. The program's tool length is the last TL before the first
/// motion (when positive); a later TL changes only the tool length the unit
/// computes with. Throws InputError naming `file_name` and the line for a
/// file with no command, a malformed line, an unknown command, an undefined
/// position, a pose out of reach, or a stored program that runs more than
/// `max_steps` lines (naming the loop).
Program import_movemaster(const std::string& text, const std::string& file_name,
                          const ImportOptions& options = {});

/// Reads `path` and imports it with import_movemaster.
Program import_movemaster_file(const std::string& path, const ImportOptions& options = {});

}  // namespace vdt
