#include "vdt/core/error.hpp"

namespace vdt {

std::string InputLocation::to_string() const {
  std::string out = file;
  if (line > 0) {
    out.append(out.empty() ? "line " : ":");
    out.append(std::to_string(line));
  }
  if (!field.empty()) {
    if (!out.empty())
      out.append(": ");
    out.append(field);
  }
  return out;
}

namespace {
std::string compose(const InputLocation& where, const std::string& what) {
  std::string out = where.to_string();
  if (out.empty())
    return what;
  out.append(": ");
  out.append(what);
  return out;
}
}  // namespace

InputError::InputError(InputLocation where, const std::string& what)
    : std::runtime_error(compose(where, what)), where_(std::move(where)), reason_(what) {}

}  // namespace vdt
