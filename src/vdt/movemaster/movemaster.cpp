#include "vdt/movemaster/movemaster.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "vdt/core/error.hpp"

namespace vdt {

namespace {

/// Largest stored-program line number: the unit holds 2048 lines
/// (shared/reference/rv-m1.md, Control_RVM1_a.m reads LR 1..2048).
constexpr int kMaxLineNumber = 2048;
/// Positions the unit holds (PD 1..629).
constexpr int kMaxPosition = 629;
/// Longest line accepted [characters]; FORTRONIQ assumes 127 for the unit, we
/// allow more and refuse only what is plainly not a command line.
constexpr size_t kMaxLineLength = 1024;

/// Argument kinds, one letter each; letters after '|' are optional.
///   n  decimal number, rounded to 0.1      p  position 1..629
///   l  line number 1..2048                 k  MS points 1..99
///   s  speed 0..9                          c  counter 1..99
///   v  signed value -32768..32767          g  grip force 0..15
///   t  grip time 0..99 (0.1 s)             i  count 0..32767
///   r  repeat count 1..32767               f  flag 0..1
///   a  pallet 1..9                         e  pallet points 1..255
///   b  signed bit +b / -b, b 0..15 (two values: bit, +1 or -1)
///   B  bit 0..15                           O  hand O or C   H  acceleration H or L
struct Spec {
  const char* name;
  const char* args;
  bool direct_only;
};

// Sources per command: docs/movemaster.md.
constexpr Spec kSpecs[] = {
    {"NT", "", false},     {"OG", "", false},     {"HO", "", false},      {"DP", "", false},
    {"IP", "", false},     {"MO", "p|O", false},  {"MS", "pk|O", false},  {"MC", "pp|O", false},
    {"MA", "pp|O", false}, {"MT", "pn|O", false}, {"MP", "nnnnn", true},  {"MJ", "nnnnn", true},
    {"DW", "nnn", false},  {"HE", "p", false},    {"PD", "pnnnnn", true}, {"PA", "aee", false},
    {"PC", "p|p", false},  {"PL", "pp", false},   {"PT", "a", false},     {"PX", "pp", false},
    {"SF", "pp", false},   {"GO", "", false},     {"GC", "", false},      {"GP", "ggt", false},
    {"GF", "f", false},    {"SP", "s|H", false},  {"TL", "n", false},     {"TI", "i", false},
    {"RN", "|ll", true},   {"ED", "", false},     {"RC", "r", false},     {"NX", "", false},
    {"GS", "l", false},    {"RT", "", false},     {"GT", "l", false},     {"SC", "c|v", false},
    {"IC", "c", false},    {"DC", "c", false},    {"CP", "c", false},     {"EQ", "vl", false},
    {"NE", "vl", false},   {"LG", "vl", false},   {"SM", "vl", false},    {"EA", "bl", false},
    {"DA", "B", false},    {"NW", "", true},      {"DL", "l|l", true},    {"ID", "", false},
    {"IN", "", false},     {"OD", "v", false},    {"OT", "v", false},     {"OB", "b", false},
    {"TB", "bl", false},   {"WH", "", true},      {"PR", "p", true},      {"LR", "l", true},
    {"CR", "c", true},     {"DR", "", true},      {"ER", "", true},       {"RS", "", true},
    {"WR", "", true},      {"TR", "", true},
};

const Spec* find_spec(std::string_view name) {
  for (const Spec& s : kSpecs)
    if (name == s.name)
      return &s;
  return nullptr;
}

bool is_blank(char c) {
  return c == ' ' || c == '\t';
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front()))
    s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back()))
    s.remove_suffix(1);
  return s;
}

bool is_digit(char c) {
  return std::isdigit(static_cast<unsigned char>(c)) != 0;
}

/// Parses one line once its location is known; every failure names it.
class LineParser {
 public:
  LineParser(const std::string& file, int line) : where_(file, line) {}

  [[noreturn]] void fail(const std::string& what) const { throw InputError(where_, what); }

  // A decimal number: optional sign, digits with an optional dot anywhere
  // (`+5`, `.5`, `5.`, `12.3457`), at least one digit; rounded to 0.1.
  double decimal(std::string_view s, const std::string& what) const {
    size_t i = (!s.empty() && (s[0] == '+' || s[0] == '-')) ? 1 : 0;
    size_t digits = 0, dots = 0;
    for (size_t k = i; k < s.size(); ++k) {
      if (is_digit(s[k]))
        ++digits;
      else if (s[k] == '.')
        ++dots;
      else
        digits = dots = kMaxLineLength;  // not a number
    }
    if (digits == 0 || digits > 15 || dots > 1)
      fail(what + ": \"" + std::string(s) + "\" is not a number (e.g. -30, +12.5, .5)");
    const std::string copy(s);
    return round_to_tenth(std::strtod(copy.c_str(), nullptr));
  }

  // A whole number within [lo, hi]; a sign only where `signed_ok`.
  long integer(std::string_view s, const std::string& what, long lo, long hi,
               bool signed_ok = false) const {
    size_t i = 0;
    if (!s.empty() && (s[0] == '+' || (signed_ok && s[0] == '-')))
      i = 1;
    bool ok = i < s.size() && s.size() - i <= 6;
    for (size_t k = i; ok && k < s.size(); ++k)
      ok = is_digit(s[k]);
    if (!ok)
      fail(what + ": \"" + std::string(s) + "\" is not a whole number");
    const long v = std::strtol(std::string(s).c_str(), nullptr, 10);
    if (v < lo || v > hi)
      fail(what + " " + std::string(s) + " outside " + std::to_string(lo) + ".." +
           std::to_string(hi));
    return v;
  }

  // One argument of kind `kind` into `c`.
  void argument(char kind, std::string_view a, UnitCommand& c) const {
    const std::string what = c.name + " argument " + std::to_string(c.values.size() + 1);
    switch (kind) {
      case 'n':
        c.values.push_back(decimal(a, what));
        return;
      case 'p':
        c.values.push_back(integer(a, "position number", 1, kMaxPosition));
        return;
      case 'l':
        c.values.push_back(integer(a, "line number", 1, kMaxLineNumber));
        return;
      case 'k':
        c.values.push_back(integer(a, "number of intermediate points", 1, 99));
        return;
      case 's':
        c.values.push_back(integer(a, "speed", 0, 9));
        return;
      case 'c':
        c.values.push_back(integer(a, "counter", 1, 99));
        return;
      case 'v':
        c.values.push_back(integer(a, what, -32768, 32767, true));
        return;
      case 'g':
        c.values.push_back(integer(a, "grip force", 0, 15));
        return;
      case 't':
        c.values.push_back(integer(a, "grip force time", 0, 99));
        return;
      case 'i':
        c.values.push_back(integer(a, what, 0, 32767));
        return;
      case 'r':
        c.values.push_back(integer(a, "repeat count", 1, 32767));
        return;
      case 'f':
        c.values.push_back(integer(a, "grip flag", 0, 1));
        return;
      case 'a':
        c.values.push_back(integer(a, "pallet", 1, 9));
        return;
      case 'e':
        c.values.push_back(integer(a, "pallet points", 1, 255));
        return;
      case 'B':
        c.values.push_back(integer(a, "bit", 0, 15));
        return;
      case 'b': {
        const bool off = !a.empty() && a[0] == '-';
        c.values.push_back(integer(off ? a.substr(1) : a, "bit", 0, 15));
        c.values.push_back(off ? -1 : 1);
        return;
      }
      case 'O':
      case 'H': {
        const char* allowed = kind == 'O' ? "OC" : "HL";
        if (a.size() != 1 || (a[0] != allowed[0] && a[0] != allowed[1]))
          fail(std::string(kind == 'O' ? "hand flag \"" : "acceleration \"") + std::string(a) +
               "\" must be " + allowed[0] + " or " + allowed[1]);
        c.flag = a[0];
        return;
      }
    }
    fail("internal: unknown argument kind");
  }

  // Splits the arguments at commas and checks them against `spec`.
  void arguments(const Spec& spec, std::string_view rest, UnitCommand& c) const {
    std::vector<std::string_view> args;
    rest = trim(rest);
    while (!rest.empty()) {
      const size_t comma = rest.find(',');
      const std::string_view a = trim(rest.substr(0, comma));
      if (a.empty())
        fail("empty argument " + std::to_string(args.size() + 1) + " of " + c.name);
      args.push_back(a);
      if (comma == std::string_view::npos)
        break;
      rest = rest.substr(comma + 1);
      if (trim(rest).empty())
        fail("empty argument " + std::to_string(args.size() + 1) + " of " + c.name);
    }
    const std::string_view kinds(spec.args);
    const size_t bar = kinds.find('|');
    const size_t required = bar == std::string_view::npos ? kinds.size() : bar;
    const size_t most = kinds.size() - (bar == std::string_view::npos ? 0 : 1);
    if (args.size() < required || args.size() > most) {
      const std::string want = required == most
                                   ? std::to_string(required)
                                   : std::to_string(required) + " to " + std::to_string(most);
      fail(c.name + " takes " + want + " argument" + (most == 1 ? "" : "s") + ", got " +
           std::to_string(args.size()));
    }
    for (size_t k = 0, kind = 0; k < args.size(); ++k, ++kind) {
      if (kinds[kind] == '|')
        ++kind;
      argument(kinds[kind], args[k], c);
    }
  }

  std::optional<UnitCommand> line(std::string_view raw) const {
    if (raw.size() > kMaxLineLength)
      fail("line longer than " + std::to_string(kMaxLineLength) + " characters");
    UnitCommand c;
    c.file_line = where_.line;
    // A comment runs from ' to the end of the line.
    std::string_view s = raw.substr(0, raw.find('\''));
    const bool comment = s.size() != raw.size();
    s = trim(s);
    // An optional line number of a stored program.
    size_t n = 0;
    while (n < s.size() && is_digit(s[n]))
      ++n;
    if (n > 0) {
      if (n < s.size() && !is_blank(s[n]))
        fail("expected a space after the line number in \"" + std::string(s) + "\"");
      c.label = static_cast<int>(integer(s.substr(0, n), "line number", 1, kMaxLineNumber));
      s = trim(s.substr(n));
    }
    if (s.empty()) {
      if (c.label == 0 || comment)
        return c.label == 0 ? std::nullopt : std::optional<UnitCommand>(c);
      fail("line number " + std::to_string(c.label) + " without a command");
    }
    command(s, c);
    return c;
  }

  void command(std::string_view s, UnitCommand& c) const {
    size_t name_end = 0;
    while (name_end < s.size() && std::isalpha(static_cast<unsigned char>(s[name_end])))
      ++name_end;
    c.name = std::string(s.substr(0, name_end));
    if (c.name.empty())
      fail("expected a command, got \"" + std::string(s) + "\"");
    std::string upper = c.name;
    for (char& u : upper)
      u = static_cast<char>(std::toupper(static_cast<unsigned char>(u)));
    if (upper != c.name && find_spec(upper))
      fail("command \"" + c.name + "\" must be upper case (" + upper + ")");
    const Spec* spec = find_spec(c.name);
    if (!spec)
      fail("unknown command \"" + c.name + "\" (docs/movemaster.md lists the language)");
    if (c.label != 0 && spec->direct_only)
      fail(c.name + " runs only in direct mode, not as stored-program line " +
           std::to_string(c.label));
    if (name_end < s.size() && !is_blank(s[name_end]))
      fail("expected a space after the command \"" + c.name + "\", got \"" + std::string(s) + "\"");
    arguments(*spec, s.substr(name_end), c);
    c.text = std::string(s);
  }

 private:
  InputLocation where_;
};

}  // namespace

double round_to_tenth(double value) {
  return std::round(value * 10.0) / 10.0;
}

std::string unit_number(double value) {
  const long tenths = std::lround(value * 10.0);
  if (tenths == 0)
    return "0";
  const long magnitude = std::labs(tenths);
  std::string s = tenths < 0 ? "-" : "";
  s += std::to_string(magnitude / 10);
  if (magnitude % 10 != 0) {
    s += '.';
    s += std::to_string(magnitude % 10);
  }
  return s;
}

std::string unit_answer_number(double value) {
  const long tenths = std::lround(value * 10.0);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%c%ld.%ld", tenths < 0 ? '-' : '+', std::labs(tenths) / 10,
                std::labs(tenths) % 10);
  return buf;
}

bool is_unit_command(std::string_view name) {
  return find_spec(name) != nullptr;
}

bool is_direct_only(std::string_view name) {
  const Spec* s = find_spec(name);
  return s && s->direct_only;
}

std::optional<UnitCommand> parse_unit_line(std::string_view line, const std::string& file,
                                           int file_line) {
  return LineParser(file, file_line).line(line);
}

std::vector<UnitCommand> parse_movemaster(std::string_view text, const std::string& file) {
  std::vector<UnitCommand> out;
  int line_no = 0;
  size_t pos = 0;
  while (pos < text.size()) {
    const size_t end = text.find_first_of("\r\n", pos);
    ++line_no;
    const std::string_view line =
        text.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
    if (auto c = parse_unit_line(line, file, line_no))
      out.push_back(std::move(*c));
    if (end == std::string_view::npos)
      break;
    pos = end + 1;
    if (text[end] == '\r' && pos < text.size() && text[pos] == '\n')
      ++pos;
  }
  return out;
}

}  // namespace vdt
