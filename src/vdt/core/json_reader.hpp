#pragma once
/// Strict reading of JSON input files. A JsonReader wraps one JSON value and the
/// path that leads to it; every accessor checks the type, finiteness and range
/// and throws InputError naming the file, line and field. `finish()` refuses
/// fields that were never read, so a misspelt field is an error, not a silent
/// default.

#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "vdt/core/error.hpp"
#include "vdt/core/pose.hpp"

namespace vdt {

using Json = nlohmann::json;

/// Parses `text` as JSON; a syntax error becomes an InputError at `where`
/// (with nlohmann's byte offset turned into a line number when `where.line` is 0).
Json parse_json(const std::string& text, const InputLocation& where);

/// Reads a whole file and parses it; a missing or unreadable file is an InputError.
Json load_json_file(const std::string& path);

/// Reads a whole text file; throws InputError when it cannot be opened.
std::string read_text_file(const std::string& path);

/// A view of one JSON object with strict accessors.
class JsonReader {
 public:
  /// `value` must outlive the reader. Throws when it is not an object.
  JsonReader(const Json& value, InputLocation where);

  /// The reader for a nested object field.
  JsonReader object(const std::string& key) const;
  /// Whether the field is present (and marks it as known).
  bool has(const std::string& key) const;

  /// Required fields. Numbers must be finite.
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
