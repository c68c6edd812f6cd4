#pragma once
/// Strict reading of JSON input files. A JsonReader wraps one JSON value and the
/// path that leads to it; every accessor checks the type, finiteness and range
/// and throws InputError naming the file, line and field. `finish()` refuses
/// fields that were never read, so a misspelt field is an error, not a silent
/// default.

#include <istream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "vdt/core/error.hpp"
#include "vdt/core/pose.hpp"

namespace vdt {

using Json = nlohmann::json;

/// Largest magnitude of any number read by JsonReader. No quantity in vdt's
/// files (mm, deg, s, Hz) is meaningfully larger (1e9 mm is 1000 km, 1e9 s 31
/// years), and the bound keeps every unit conversion and fixed-decimal
/// rounding of a value that was read finite (1e9 * 1e9 < 2^63).
inline constexpr double kMaxNumberMagnitude = 1e9;
/// Deepest nesting of arrays and objects a JSON input may have. vdt's formats
/// need 7 (a program's embedded scene); the bound keeps every recursive walk
/// of a document (copy, dump, destruction) far from the stack's end.
inline constexpr int kMaxJsonDepth = 64;
/// Default bound on the size of a file read whole [bytes]: robot descriptions,
/// MOVEMASTER programs and GUI scripts are far smaller.
inline constexpr size_t kMaxTextFileBytes = size_t{16} << 20;
/// Default bound on a JSON file parsed from disk [bytes]: a program of a few
/// million waypoints (about 250 bytes each).
inline constexpr size_t kMaxJsonFileBytes = size_t{2} << 30;

/// Parses `text` as strict JSON: a syntax error, a number out of a double's
/// range, nesting deeper than kMaxJsonDepth or a key repeated in one object is
/// an InputError at `where`, with the line (counted from `where.line`, or from
/// 1 when it is 0) and, for a repeated key, its field.
Json parse_json(const std::string& text, const InputLocation& where);

/// Parses a file with parse_json's checks, reading it in pieces (a file that
/// is not JSON fails at its first bad byte, whatever its length). A missing or
/// unreadable file, or one longer than `max_bytes`, is an InputError.
Json load_json_file(const std::string& path, size_t max_bytes = kMaxJsonFileBytes);

/// Reads a whole text file; throws InputError when it cannot be opened, is a
/// directory or is longer than `max_bytes` (checked while reading, so
/// /dev/zero fails after `max_bytes`).
std::string read_text_file(const std::string& path, size_t max_bytes = kMaxTextFileBytes);

/// What read_bounded_line found.
enum class LineRead {
  Line,     ///< a line ending in '\n' (removed, and a '\r' before it)
  Last,     ///< a last line without '\n' (a torn write, or a file without a final newline)
  TooLong,  ///< a line longer than the bound: `line` is empty and the rest of the line
            ///< is not read (each further call reads at most the bound of it again)
  End,      ///< no more input
};

/// Reads one line of at most `max_bytes` bytes from `in` into `line`, never
/// holding more than `max_bytes` of it, whatever the input's length.
LineRead read_bounded_line(std::istream& in, std::string& line, size_t max_bytes);

/// A view of one JSON object with strict accessors.
class JsonReader {
 public:
  /// `value` must outlive the reader. Throws when it is not an object.
  JsonReader(const Json& value, InputLocation where);

  /// The reader for a nested object field.
  JsonReader object(const std::string& key) const;
  /// Whether the field is present (and marks it as known).
  bool has(const std::string& key) const;

  /// Required fields. Numbers must be finite and at most kMaxNumberMagnitude
  /// in magnitude; integers must fit an int.
  double number(const std::string& key) const;
  int integer(const std::string& key) const;
  bool boolean(const std::string& key) const;
  std::string string(const std::string& key) const;
  /// A number that must lie in [lo, hi].
  double number_in(const std::string& key, double lo, double hi) const;
  /// A number that must be > 0.
  double positive(const std::string& key) const;
  /// An array of exactly `n` finite numbers (n = 0: any length).
  std::vector<double> numbers(const std::string& key, size_t n = 0) const;
  Vector3d vec3(const std::string& key) const;
  /// The raw value (marks the field as known).
  const Json& raw(const std::string& key) const;
  /// A string that must be one of `allowed`.
  std::string choice(const std::string& key, const std::vector<std::string>& allowed) const;

  /// Optional fields: `fallback` when absent, the same checks when present.
  double number_or(const std::string& key, double fallback) const;
  bool boolean_or(const std::string& key, bool fallback) const;
  std::string string_or(const std::string& key, const std::string& fallback) const;

  /// The location of a field of this object, for messages about its value.
  InputLocation at(const std::string& key) const;
  /// The location of this object.
  const InputLocation& where() const { return where_; }
  const Json& json() const { return value_; }

  /// Throws naming the first field that no accessor has read.
  void finish() const;

  /// Throws an InputError at field `key` with `what`.
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

 private:
  const Json& require(const std::string& key) const;
  void check_magnitude(double d, const std::string& key) const;
  const Json& value_;
  InputLocation where_;
  mutable std::set<std::string> seen_;
};

/// The location of element `index` of array field `key` under `parent`.
InputLocation element_location(const InputLocation& parent, const std::string& key, size_t index);

/// Short description of a JSON value for messages: `"abc"`, `12.5`, `an object`.
std::string describe_json(const Json& value);

/// Checks the `"units"` object of a file header: length must be `length_unit`
/// and angle `angle_unit` (either may be empty to skip the check).
void check_units(const JsonReader& header, const std::string& length_unit,
                 const std::string& angle_unit);

}  // namespace vdt
