#include "cli_util.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>

#include "vdt/core/error.hpp"

namespace vdt::cli {

namespace {
std::map<const CLI::App*, Action>& actions() {
  static std::map<const CLI::App*, Action> table;
  return table;
}
}  // namespace

void set_action(CLI::App* command, Action action) {
  actions()[command] = std::move(action);
}

Action chosen_action(const CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands()) {
    if (auto nested = chosen_action(*sub))
      return nested;
    if (auto it = actions().find(sub); it != actions().end())
      return it->second;
  }
  return nullptr;
}

double parse_number(const std::string& text, const std::string& what) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE)
    throw InputError({"", 0, what}, "not a number: \"" + text + "\"");
  if (!std::isfinite(v))
    throw InputError({"", 0, what}, "not a finite number: \"" + text + "\"");
  return v;
}

double tidy(double value) {
  const double r = std::round(value * 1e6) / 1e6;
  return r == 0 ? 0.0 : r;  // no "-0.0"
}

void print_json(const nlohmann::ordered_json& value) {
  std::cout << value.dump() << "\n";
}

}  // namespace vdt::cli
