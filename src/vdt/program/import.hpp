#pragma once
/// Import of a drive-unit program (MOVEMASTER command text) by simulating the
/// drive unit (docs/program.md): a table of positions, the current joints and
/// pose, the tool length, the speed and the hand. Every motion command
/// appends a waypoint, GC / GO append gripper events.

#include <string>

#include <nlohmann/json.hpp>

#include "vdt/program/program.hpp"

namespace vdt {

/// Options of import_movemaster.
struct ImportOptions {
  std::string robot = "rv-m1";  ///< robot description: a name or a path
  double tool_length = -1;      ///< [m] assumed until the first TL; <= 0: the description's
  nlohmann::json scene;         ///< embedded in the program as-is; null for none
  std::string source;           ///< recorded as Program::source
};

/// Parses and simulates drive-unit commands. Understood: NT, OG, TL, SP, PD,
/// MO, MS, MP, MJ, DW, HE, GO, GC, GP, one per line, upper case, arguments
/// separated by commas (spaces around them allowed), numbers with at most one
/// decimal. Blank lines are skipped; LF, CR LF and CR end lines. Anything
/// else -- an unknown command, a malformed line, a move to an undefined
/// position, a pose out of reach, a TL that changes the tool length after
/// the first motion -- throws InputError naming `file_name` and the line.
Program import_movemaster(const std::string& text, const std::string& file_name,
                          const ImportOptions& options = {});

/// Reads `path` and imports it with import_movemaster.
Program import_movemaster_file(const std::string& path, const ImportOptions& options = {});

}  // namespace vdt
