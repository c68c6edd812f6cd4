#pragma once
/// Export of a program for the real robot and for other tools
/// (docs/program.md): MOVEMASTER drive-unit text with a metadata file beside
/// it, CSV, and a plain JSON list. Files are in mm, degrees and seconds.

#include <string>
#include <vector>

#include "vdt/program/program.hpp"

namespace vdt {

/// Positions the drive unit can hold (PD 1..629).
inline constexpr int kMaxDrivePositions = 629;
/// Lines of a stored program the drive unit can hold (line numbers 1..2048;
/// shared/reference/rv-m1.md, FORTRONIQ's command table).
inline constexpr int kMaxStoredLines = 2048;


/// What to write.
enum class ExportFormat {
  Movemaster,  ///< drive-unit commands: NT, TL, SP, OG, PD ..., MO / MS ..., GC / GO + TI
  Csv,         ///< one row per waypoint
  Json,        ///< "vdt-export": waypoints and events in mm / deg
  Urscript,    ///< any 6-axis arm: movej / movel (program/trajectory_export.hpp)
};

/// An edit made to the program after it was taught (in the window), listed
/// in the MOVEMASTER metadata.
struct ExportEdit {
  std::string kind;         ///< "delete_waypoint", "set_waypoint", "insert_waypoint", ...
  int waypoint = -1;        ///< the waypoint edited (0-based); -1 unknown
  double t = 0;             ///< when it was made, from the start of teaching [s]
  std::string description;  ///< one line, e.g. "move waypoint 3"
};

/// Options of export_program.
struct ExportOptions {
  ExportFormat format = ExportFormat::Movemaster;
  int speed = 5;            ///< MOVEMASTER: SP value, 0..9 (9 fastest)
  bool crlf = false;        ///< MOVEMASTER: end lines with CR LF instead of LF
  double grip_dwell = 0.5;  ///< MOVEMASTER: TI after each GC / GO [s], 0..3276.7 (0: no TI)
  bool stored = false;      ///< MOVEMASTER: a numbered program ending in ED, run by RN
  std::vector<ExportEdit> edits;  ///< MOVEMASTER: the edits since teaching, for the metadata
};

/// Version of OUT.meta.json (format "vdt-movemaster-meta"). 3 added
/// "program_sha256" (the SHA-256 of the program text beside it), "scene" (the
/// program's scene or null, the one vdt send verifies in) and "edits".
inline constexpr int kMovemasterMetaVersion = 3;

/// The exported text, or the waypoint the drive unit could not reach.
struct ExportResult {
  std::string text;          ///< the file's contents (empty on failure)
  std::string meta;          ///< MOVEMASTER: contents of OUT.meta.json; empty otherwise
  int failed_waypoint = -1;  ///< index of the first waypoint whose rounded pose is out of reach
  std::string failure;       ///< why, in mm and degrees, from IkResult::message

  bool ok() const { return failed_waypoint < 0; }
};

/// Exports `program`; `model` must be the program's robot with its tool
/// length (load_program_robot). For MOVEMASTER every pose is rounded to
/// 0.1 mm / 0.1 deg and solved with solve_ik: the first one out of reach is
/// returned as a failure. A waypoint whose rounded pose is the one the arm is
/// already at (after OG: the origin) gets no motion, and equal poses share
/// one position number. `stored` numbers the lines 10, 20, ... when they fit
/// the unit's 2048 lines, else 5, 2 or 1 apart. Throws InputError (field
/// "waypoints") when the program needs more than kMaxDrivePositions positions
/// or, stored, more than kMaxStoredLines lines (naming the counts and the
/// refinement tolerance that would make it fit), when the tool length
/// is not a multiple of 0.1 mm, or when `options.speed` is outside 0..9.
ExportResult export_program(const Program& program, const RobotModel& model,
                            const ExportOptions& options = {});

/// Parses "movemaster", "csv" or "json"; throws InputError naming `field` otherwise.
ExportFormat parse_export_format(const std::string& name, const std::string& field = "format");

}  // namespace vdt
