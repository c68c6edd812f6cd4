#pragma once
/// Errors of the second kind (see docs/architecture.md): a bad argument or a
/// bad file. Each carries where it was found, so the message can name the file,
/// the line and the field at fault.

#include <stdexcept>
#include <string>
#include <string_view>

namespace vdt {

/// Where in an input something was found. Every member is optional: an empty
/// file, a zero line or an empty field is left out of the message.
struct InputLocation {
  InputLocation() = default;
  InputLocation(std::string file_, int line_ = 0, std::string field_ = "")
      : file(std::move(file_)), line(line_), field(std::move(field_)) {}

  std::string file;   ///< path of the file, or a name such as "<stdin>"
  int line = 0;       ///< 1-based line number, 0 when not line-oriented
  std::string field;  ///< JSON-pointer-like path of the field, e.g. "objects[2].size"

  /// "file:line: field" with the empty parts left out.
  std::string to_string() const;
};

/// `text` made safe for a terminal: control characters (and DEL) become C
/// escapes (\n, \t, \x01) and bytes that are not valid UTF-8 become \xNN;
/// printable text, including valid UTF-8, is kept.
std::string escape_for_message(std::string_view text);

/// Thrown for bad input: a malformed file, an out-of-range argument. The
/// message names the location and the offending value; control characters and
/// invalid UTF-8 in it are escaped (escape_for_message).
class InputError : public std::runtime_error {
 public:
  InputError(InputLocation where, const std::string& what);

  const InputLocation& where() const { return where_; }
  /// The message without the location prefix.
  const std::string& reason() const { return reason_; }

 private:
  InputLocation where_;
  std::string reason_;
};

}  // namespace vdt
