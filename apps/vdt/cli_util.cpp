#include "cli_util.hpp"

#include <signal.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <regex>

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

bool is_decimal_number(const std::string& text) {
  static const std::regex kDecimal(R"([+-]?([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][+-]?[0-9]+)?)");
  if (!std::regex_match(text, kDecimal))
    return false;
  errno = 0;
  const double v = std::strtod(text.c_str(), nullptr);
  return errno != ERANGE && std::isfinite(v);
}

void make_options_strict(CLI::App& app) {
  static const CLI::Validator kNumber(
      [](std::string& s) {
        return is_decimal_number(s) ? std::string()
                                    : "expected a finite decimal number, got \"" + s + "\"";
      },
      "");
  static const CLI::Validator kInteger(
      [](std::string& s) {
        static const std::regex kDigits("-?[0-9]{1,18}");
        return std::regex_match(s, kDigits) ? std::string()
                                            : "expected a whole number, got \"" + s + "\"";
      },
      "");
  static const CLI::Validator kUnsigned(
      [](std::string& s) {
        static const std::regex kDigits("[0-9]{1,19}");
        return std::regex_match(s, kDigits)
                   ? std::string()
                   : "expected a whole number of at least 0, got \"" + s + "\"";
      },
      "");
  static const CLI::Validator kNonEmpty(
      [](std::string& s) { return s.empty() ? std::string("must not be empty") : std::string(); },
      "");
  for (CLI::Option* option : app.get_options()) {
    if (option->get_expected_min() == 0)
      continue;  // a flag
    // "FLOAT", or "FLOAT:POSITIVE" once a validator has described itself.
    std::string type = option->get_type_name();
    type = type.substr(0, type.find_first_of(": "));
    if (type == "FLOAT")
      option->check(kNumber);
    else if (type == "INT")
      option->check(kInteger);
    else if (type == "UINT")
      option->check(kUnsigned);
    else
      option->check(kNonEmpty);
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    make_options_strict(*sub);
}

double parse_number(const std::string& text, const std::string& what) {
  if (!is_decimal_number(text))
    throw InputError({"", 0, what}, "not a finite decimal number: \"" + text + "\"");
  const double v = std::strtod(text.c_str(), nullptr);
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

namespace {
// Set by SIGINT / SIGTERM once stop_on_signals() has run.
std::atomic<bool> g_stop_requested{false};
extern "C" void on_stop_signal(int) {
  g_stop_requested.store(true);
}
}  // namespace

std::atomic<bool>& stop_on_signals() {
  g_stop_requested.store(false);
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
  return g_stop_requested;
}

}  // namespace vdt::cli
