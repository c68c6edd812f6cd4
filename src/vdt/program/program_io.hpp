#pragma once
/// The program file: format "vdt-program", version 4, JSON in mm, degrees and
/// seconds (docs/program.md). Writing is deterministic -- the same program
/// gives the same bytes, and save -> load -> save is byte-identical -- and
/// reading is strict: unknown fields, wrong types, non-finite numbers, times
/// going backwards, events pointing past the waypoints and a tcp that
/// disagrees with the forward kinematics of the joints are InputErrors naming
/// the file and the field, e.g. "prog.json: waypoints[12].tcp.position: ...".

#include <string>

#include <nlohmann/json.hpp>

#include "vdt/program/program.hpp"

namespace vdt {

/// Version of the "vdt-program" format written here. Version 2 turned J1's
/// sense (positive clockwise seen from above, as the drive unit); a version-1
/// file is read by negating each waypoint's J1 (the poses are unchanged).
/// Version 3 (issue 24) records GP's force on each close event ("grip"); a
/// close of an older file has the unit's power-on GP 10, 6, 3.
/// Version 4 (issue 26) writes every joint of any arm (mm for a prismatic
/// one) and each tcp's "quaternion" [w, x, y, z]; an older file's is
/// computed from its joints, and robot "urdf" names any arm's description.
inline constexpr int kProgramFormatVersion = 4;

/// The program as a vdt-program JSON document (mm, deg, s). Numbers are
/// rounded to fixed decimals (time 1e-9 s, lengths 1e-9 mm, angles 1e-12 deg).
nlohmann::ordered_json program_to_json(const Program& program);

/// Reads and validates a vdt-program document. `file_name` names it in
/// messages. Loads the robot description the program names (with its tool
/// length) to check every tcp against the joints' forward kinematics.
Program program_from_json(const nlohmann::json& json, const std::string& file_name);

/// Writes the program to `path` atomically (write_file_atomically); one
/// waypoint or event per line.
void save_program(const std::string& path, const Program& program);

/// Reads and validates a program file; throws InputError naming file and field.
Program load_program(const std::string& path);

/// The robot description a program names, with its tool length; throws
/// InputError when it cannot be loaded.
RobotModel load_program_robot(const Program& program);

}  // namespace vdt
