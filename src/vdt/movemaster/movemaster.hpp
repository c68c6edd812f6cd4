#pragma once
/// The drive unit's command language (MOVEMASTER commands of the RV-M1,
/// docs/movemaster.md): parsing text into commands with checked arguments,
/// and the unit's number formats. Pure functions; the unit that runs the
/// commands is drive_unit.hpp.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vdt {

/// One parsed command line.
struct UnitCommand {
  int file_line = 0;  ///< 1-based line of the file the command came from
  int label = 0;      ///< stored-program line number ("10 MO 1"); 0 in direct mode
  std::string name;   ///< two upper-case letters, e.g. "MO"; empty for a comment line
  std::vector<double>
      values;        ///< numeric arguments in order (mm, deg, counts), numbers rounded to 0.1
  char flag = 0;     ///< 'O' / 'C' (hand) or 'H' / 'L' (acceleration); 0 when absent
  std::string text;  ///< the command as written, without its line number and comment
};

/// Parses one line. Returns nullopt for a blank line or a direct-mode comment
/// line (`' text`); a numbered comment line (`10 ' text`) is a command with an
/// empty name, kept as a jump target. Throws InputError at {file, file_line}
/// naming what is wrong: an unknown command, a lower-case command, a wrong
/// number of arguments, a malformed or out-of-range number.
std::optional<UnitCommand> parse_unit_line(std::string_view line, const std::string& file,
                                           int file_line);

/// Parses a whole text: lines end in LF, CR LF or CR. The fuzzing entry point:
/// it either returns the commands or throws InputError.
std::vector<UnitCommand> parse_movemaster(std::string_view text, const std::string& file);

/// Whether `name` is a command of the language (docs/movemaster.md).
bool is_unit_command(std::string_view name);

/// Whether the command runs only in direct mode (MJ, MP, PD, DL, RN and the
/// reading commands): the unit refuses it as a stored-program line.
bool is_direct_only(std::string_view name);

/// A value in the form the unit is sent: rounded to 0.1, at most one decimal,
/// no "+" and no "-0" (`420`, `-222.1`).
std::string unit_number(double value);

/// A value in the form the unit answers with: a sign and one decimal
/// (`+420.0`, `-0.5`), as the public clients compare against.
std::string unit_answer_number(double value);

/// `value` rounded to the unit's resolution of 0.1 (half away from zero).
double round_to_tenth(double value);

}  // namespace vdt
