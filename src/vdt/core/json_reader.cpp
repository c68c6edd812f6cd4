#include "vdt/core/json_reader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace vdt {

namespace {

std::string join_field(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

const char* type_name(const Json& v) {
  if (v.is_null())
    return "null";
  if (v.is_boolean())
    return "a boolean";
  if (v.is_number())
    return "a number";
  if (v.is_string())
    return "a string";
  if (v.is_array())
    return "an array";
  return "an object";
}

}  // namespace

std::string describe_json(const Json& value) {
  if (value.is_string() || value.is_number() || value.is_boolean() || value.is_null()) {
    std::string s = value.dump();
    if (s.size() > 60)
      s = s.substr(0, 57) + "...";
    return s;
  }
  return type_name(value);
}

Json parse_json(const std::string& text, const InputLocation& where) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    InputLocation at = where;
    if (at.line == 0 && e.byte > 0) {
      // Turn the byte offset of the error into a line number.
      const size_t end = std::min<size_t>(e.byte, text.size());
      at.line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + end, '\n'));
    }
    std::string msg = e.what();
    // nlohmann prefixes "[json.exception.parse_error.101] parse error at line ..: "
    if (auto pos = msg.find("parse error"); pos != std::string::npos)
      msg = msg.substr(pos);
    throw InputError(at, "invalid JSON: " + msg);
  } catch (const Json::exception& e) {
    // e.g. a number too large for a double (1e999)
    std::string msg = e.what();
    if (auto pos = msg.find("] "); pos != std::string::npos)
      msg = msg.substr(pos + 2);
    throw InputError(where, "invalid JSON: " + msg);
  }
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError({path, 0, ""}, "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Json load_json_file(const std::string& path) {
  return parse_json(read_text_file(path), {path, 0, ""});
}

JsonReader::JsonReader(const Json& value, InputLocation where)
    : value_(value), where_(std::move(where)) {
  if (!value_.is_object())
    throw InputError(where_, std::string("expected an object, got ") + describe_json(value_));
}

InputLocation JsonReader::at(const std::string& key) const {
  InputLocation loc = where_;
  loc.field = join_field(where_.field, key);
  return loc;
}

void JsonReader::fail(const std::string& key, const std::string& what) const {
  throw InputError(at(key), what);
}

bool JsonReader::has(const std::string& key) const {
  seen_.insert(key);
  return value_.contains(key);
}

const Json& JsonReader::require(const std::string& key) const {
  seen_.insert(key);
  auto it = value_.find(key);
  if (it == value_.end())
    fail(key, "missing required field");
  return *it;
}

const Json& JsonReader::raw(const std::string& key) const {
  return require(key);
}

JsonReader JsonReader::object(const std::string& key) const {
  const Json& v = require(key);
  if (!v.is_object())
    fail(key, std::string("expected an object, got ") + describe_json(v));
  return JsonReader(v, at(key));
}

double JsonReader::number(const std::string& key) const {
  const Json& v = require(key);
  if (!v.is_number())
    fail(key, std::string("expected a number, got ") + describe_json(v));
  const double d = v.get<double>();
  if (!std::isfinite(d))
    fail(key, "expected a finite number, got " + describe_json(v));
  return d;
}

int JsonReader::integer(const std::string& key) const {
  const Json& v = require(key);
  if (!v.is_number_integer())
    fail(key, std::string("expected an integer, got ") + describe_json(v));
  return v.get<int>();
}

bool JsonReader::boolean(const std::string& key) const {
  const Json& v = require(key);
  if (!v.is_boolean())
    fail(key, std::string("expected true or false, got ") + describe_json(v));
  return v.get<bool>();
}

std::string JsonReader::string(const std::string& key) const {
  const Json& v = require(key);
  if (!v.is_string())
    fail(key, std::string("expected a string, got ") + describe_json(v));
  return v.get<std::string>();
}

double JsonReader::number_in(const std::string& key, double lo, double hi) const {
  const double d = number(key);
  if (d < lo || d > hi) {
    std::ostringstream ss;
    ss << "value " << d << " outside [" << lo << ", " << hi << "]";
    fail(key, ss.str());
  }
  return d;
}

double JsonReader::positive(const std::string& key) const {
  const double d = number(key);
  if (!(d > 0)) {
    std::ostringstream ss;
    ss << "expected a positive number, got " << d;
    fail(key, ss.str());
  }
  return d;
}

std::vector<double> JsonReader::numbers(const std::string& key, size_t n) const {
  const Json& v = require(key);
  if (!v.is_array())
    fail(key, std::string("expected an array of numbers, got ") + describe_json(v));
  if (n != 0 && v.size() != n)
    fail(key, "expected " + std::to_string(n) + " numbers, got " + std::to_string(v.size()));
  std::vector<double> out;
  out.reserve(v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    const Json& e = v[i];
    const std::string field = key + "[" + std::to_string(i) + "]";
    if (!e.is_number())
      fail(field, std::string("expected a number, got ") + describe_json(e));
    const double d = e.get<double>();
    if (!std::isfinite(d))
      fail(field, "expected a finite number, got " + describe_json(e));
    out.push_back(d);
  }
  return out;
}

Vector3d JsonReader::vec3(const std::string& key) const {
  const auto v = numbers(key, 3);
  return {v[0], v[1], v[2]};
}

std::string JsonReader::choice(const std::string& key,
                               const std::vector<std::string>& allowed) const {
  const std::string s = string(key);
  for (const auto& a : allowed)
    if (s == a)
      return s;
  std::string list;
  for (const auto& a : allowed)
    list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
  fail(key, "unknown value \"" + s + "\", expected one of " + list);
}

double JsonReader::number_or(const std::string& key, double fallback) const {
  return has(key) ? number(key) : fallback;
}

bool JsonReader::boolean_or(const std::string& key, bool fallback) const {
  return has(key) ? boolean(key) : fallback;
}

std::string JsonReader::string_or(const std::string& key, const std::string& fallback) const {
  return has(key) ? string(key) : fallback;
}

void JsonReader::finish() const {
  for (auto it = value_.begin(); it != value_.end(); ++it) {
    if (!seen_.count(it.key()))
      fail(it.key(), "unknown field");
  }
}

InputLocation element_location(const InputLocation& parent, const std::string& key, size_t index) {
  InputLocation loc = parent;
  loc.field = join_field(parent.field, key) + "[" + std::to_string(index) + "]";
  return loc;
}

void check_units(const JsonReader& header, const std::string& length_unit,
                 const std::string& angle_unit) {
  const JsonReader units = header.object("units");
  if (!length_unit.empty()) {
    const std::string l = units.string("length");
    if (l != length_unit)
      units.fail("length", "unsupported unit \"" + l + "\", expected \"" + length_unit + "\"");
  }
  if (!angle_unit.empty()) {
    const std::string a = units.string("angle");
    if (a != angle_unit)
      units.fail("angle", "unsupported unit \"" + a + "\", expected \"" + angle_unit + "\"");
  }
  units.finish();
}

}  // namespace vdt
