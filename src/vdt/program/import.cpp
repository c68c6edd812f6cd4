#include "vdt/program/import.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "vdt/core/error.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/core/units.hpp"
#include "vdt/program/export.hpp"

namespace vdt {

namespace {

/// Nominal speeds of the simulated unit at SP n: TCP (n + 1) * 30 mm/s and
/// joints (n + 1) * 12 deg/s; a move takes the longer of the two times.
constexpr double kTcpSpeedPerStep = 0.030;               // [m/s]
constexpr double kJointSpeedPerStep = deg_to_rad(12.0);  // [rad/s]
/// Speed assumed until the first SP.
constexpr int kDefaultSpeed = 5;
/// Time a GC or GO takes [s].
constexpr double kGripTime = 0.5;
// Most digits before the point of a number in a drive-unit program (the
// unit's values are at most 4 digits: +-9999.9 mm or deg).
constexpr size_t kMaxIntegerDigits = 5;

/// One command line split into its name and arguments.
struct CommandLine {
  std::string name;
  std::vector<std::string> args;
};

bool is_blank(char c) {
  return c == ' ' || c == '\t';
}

std::string trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && is_blank(s[a]))
    ++a;
  while (b > a && is_blank(s[b - 1]))
    --b;
  return s.substr(a, b - a);
}

/// The simulated drive unit, reading one file.
class DriveUnit {
 public:
  DriveUnit(const std::string& file, const ImportOptions& options)
      : file_(file), options_(options) {
    model_ = load_robot_model(options.robot, options.tool_length);
    program_.robot_name = model_.name;
    program_.robot_hash = model_.content_hash;
    program_.tool_length = model_.dims.tool_length;
    program_.scene = options.scene;
    program_.source = options.source;
    pose_ = tool_pose5(model_, q_);
  }

  void run_line(const std::string& raw, int line_no) {
    line_ = line_no;
    const std::string text = trim(raw);
    if (text.empty())
      return;
    const CommandLine c = split(text);
    any_command_ = true;
    // Dispatch on the command.
    if (c.name == "NT") {
      expect_args(c, 0);
      q_ = Joints{};
      pose_ = tool_pose5(model_, q_);
    } else if (c.name == "OG") {
      expect_args(c, 0);
      move_to_joints(Joints{}, Motion::Joint);
    } else if (c.name == "TL") {
      expect_args(c, 1);
      set_tool_length(number(c.args[0], "tool length"));
    } else if (c.name == "SP") {
      expect_args(c, 1, 2);
      speed_ = integer(c.args[0], "speed", 0, 9);
      if (c.args.size() == 2 && c.args[1] != "H" && c.args[1] != "L")
        fail("acceleration \"" + c.args[1] + "\" must be H or L");
    } else if (c.name == "PD") {
      expect_args(c, 6);
      const int n = position_number(c.args[0]);
      std::array<double, 5> v;
      static const char* names[] = {"x", "y", "z", "pitch", "roll"};
      for (int k = 0; k < 5; ++k)
        v[k] = number(c.args[k + 1], names[k]);
      positions_[n] = v;
    } else if (c.name == "MO") {
      expect_args(c, 1, 2);
      const int n = defined_position(c.args[0]);
      if (c.args.size() == 2)
        hand_flag(c.args[1]);
      move_to_pose(*positions_[n], Motion::Joint, "position " + std::to_string(n));
    } else if (c.name == "MS") {
      expect_args(c, 2, 3);
      const int n = defined_position(c.args[0]);
      integer(c.args[1], "number of intermediate points", 1, 99);
      if (c.args.size() == 3)
        hand_flag(c.args[2]);
      move_to_pose(*positions_[n], Motion::Straight, "position " + std::to_string(n));
    } else if (c.name == "MP") {
      expect_args(c, 5);
      std::array<double, 5> v;
      static const char* names[] = {"x", "y", "z", "pitch", "roll"};
      for (int k = 0; k < 5; ++k)
        v[k] = number(c.args[k], names[k]);
      move_to_pose(v, Motion::Joint, "the pose");
    } else if (c.name == "MJ") {
      expect_args(c, 5);
      Joints q = q_;
      for (int j = 0; j < kNumJoints; ++j) {
        // std::string("J"), not "J" + a temporary: GCC 12 warns falsely on
        // that at -O3 (-Wrestrict, bug 105329).
        const std::string field = std::string("J") + std::to_string(j + 1) + " increment";
        q[j] += deg_to_rad(number(c.args[j], field));
      }
      for (int j = 0; j < kNumJoints; ++j)
        if (q[j] < model_.lower[j] - 1e-12 || q[j] > model_.upper[j] + 1e-12)
          fail("MJ takes J" + std::to_string(j + 1) + " to " + format1(rad_to_deg(q[j])) +
               " deg, outside [" + format1(rad_to_deg(model_.lower[j])) + ", " +
               format1(rad_to_deg(model_.upper[j])) + "]");
      move_to_joints(q, Motion::Joint);
    } else if (c.name == "DW") {
      expect_args(c, 3);
      std::array<double, 5> v = current_unit_pose();
      static const char* names[] = {"dx", "dy", "dz"};
      for (int k = 0; k < 3; ++k)
        v[k] += number(c.args[k], names[k]);
      move_to_pose(v, Motion::Joint, "the displaced pose");
    } else if (c.name == "HE") {
      expect_args(c, 1);
      positions_[position_number(c.args[0])] = current_unit_pose();
    } else if (c.name == "GC" || c.name == "GO") {
      expect_args(c, 0);
      grip(c.name == "GC");
    } else if (c.name == "GP") {
      expect_args(c, 3);
      integer(c.args[0], "starting grip force", 0, 15);
      integer(c.args[1], "holding grip force", 0, 15);
      integer(c.args[2], "grip force time", 0, 99);
    } else {
      fail("unknown or unsupported command \"" + c.name +
           "\"; supported: NT, OG, TL, SP, PD, MO, MS, MP, MJ, DW, HE, GO, GC, GP");
    }
  }

  Program finish() {
    // A program must move the arm: an empty file, or one of settings only, is
    // not a program.
    if (program_.waypoints.empty())
      throw InputError({file_}, line_ == 0 || !any_command_
                                    ? "empty program: no command at all"
                                    : "no motion: no command moves the arm (MO, MS, MP, MJ, DW, "
                                      "OG, HE ...)");
    return std::move(program_);
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw InputError({file_, line_}, what); }

  static std::string format1(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f", v);
    return buf;
  }

  // Splits "XX a, b, c" into the name and trimmed arguments.
  CommandLine split(const std::string& text) const {
    CommandLine c;
    size_t name_end = 0;
    while (name_end < text.size() && std::isalpha(static_cast<unsigned char>(text[name_end])))
      ++name_end;
    c.name = text.substr(0, name_end);
    if (c.name.empty())
      fail("expected a command, got \"" + text + "\"");
    for (char& ch : c.name) {
      if (std::islower(static_cast<unsigned char>(ch))) {
        std::string upper = c.name;
        for (char& u : upper)
          u = static_cast<char>(std::toupper(static_cast<unsigned char>(u)));
        fail("command \"" + c.name + "\" must be upper case (" + upper + ")");
      }
    }
    if (name_end == text.size())
      return c;
    if (!is_blank(text[name_end]))
      fail("expected a space after the command \"" + c.name + "\", got \"" + text + "\"");
    const std::string rest = text.substr(name_end);
    size_t start = 0;
    while (true) {
      const size_t comma = rest.find(',', start);
      const std::string arg =
          trim(rest.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      if (arg.empty())
        fail("empty argument " + std::to_string(c.args.size() + 1) + " of " + c.name);
      c.args.push_back(arg);
      if (comma == std::string::npos)
        break;
      start = comma + 1;
    }
    return c;
  }

  void expect_args(const CommandLine& c, size_t lo, size_t hi = 0) const {
    if (hi == 0)
      hi = lo;
    if (c.args.size() < lo || c.args.size() > hi) {
      const std::string want =
          lo == hi ? std::to_string(lo) : std::to_string(lo) + " to " + std::to_string(hi);
      fail(c.name + " takes " + want + " argument" + (hi == 1 ? "" : "s") + ", got " +
           std::to_string(c.args.size()));
    }
  }

  // A number with at most one decimal: -?digits(.digit)?
  double number(const std::string& s, const std::string& what) const {
    size_t i = (s[0] == '-') ? 1 : 0;
    const size_t digits_start = i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i])))
      ++i;
    bool ok = i > digits_start;
    if (ok && i < s.size() && s[i] == '.') {
      ++i;
      ok = i + 1 == s.size() && std::isdigit(static_cast<unsigned char>(s[i]));
      if (ok)
        ++i;
    }
    if (!ok || i != s.size())
      fail(what + ": \"" + s + "\" is not a number with at most one decimal (e.g. -30 or 12.5)");
    // No drive-unit value has more integer digits (lengths in mm, degrees).
    if (s.find('.') == std::string::npos ? s.size() - digits_start > kMaxIntegerDigits
                                         : s.find('.') - digits_start > kMaxIntegerDigits)
      fail(what + ": \"" + s.substr(0, 20) + (s.size() > 20 ? "..." : "") + "\" has more than " +
           std::to_string(kMaxIntegerDigits) + " digits before the point");
    return std::strtod(s.c_str(), nullptr);
  }

  int integer(const std::string& s, const std::string& what, int lo, int hi) const {
    bool ok = !s.empty() && s.size() <= 6;
    for (char ch : s)
      ok = ok && std::isdigit(static_cast<unsigned char>(ch));
    if (!ok)
      fail(what + ": \"" + s + "\" is not a whole number");
    const int v = std::stoi(s);
    if (v < lo || v > hi)
      fail(what + " " + s + " outside " + std::to_string(lo) + ".." + std::to_string(hi));
    return v;
  }

  int position_number(const std::string& s) const {
    return integer(s, "position number", 1, kMaxDrivePositions);
  }

  int defined_position(const std::string& s) const {
    const int n = position_number(s);
    if (!positions_[n])
      fail("position " + s + " is not defined (no PD or HE before)");
    return n;
  }

  void set_tool_length(double mm) {
    if (!(mm > 0))
      fail("tool length " + format1(mm) + " mm must be positive");
    const double m = mm_to_m(mm);
    if (std::abs(m - program_.tool_length) < 1e-9)
      return;
    if (!program_.waypoints.empty())
      fail("TL " + format1(mm) + " changes the tool length (" +
           format1(m_to_mm(program_.tool_length)) +
           " mm) after the first motion; a vdt program has one tool length");
    try {
      model_ = load_robot_model(options_.robot, m);
    } catch (const InputError& e) {
      fail(std::string("cannot use the tool length: ") + e.what());
    }
    program_.tool_length = model_.dims.tool_length;
    pose_ = tool_pose5(model_, q_);
  }

  // "O" or "C" after MO / MS: sets the hand before the move.
  void hand_flag(const std::string& flag) {
    if (flag != "O" && flag != "C")
      fail("hand flag \"" + flag + "\" must be O or C");
    const bool closed = flag == "C";
    if (hand_closed_ && *hand_closed_ == closed)
      return;
    if (hand_closed_ && !program_.waypoints.empty())
      grip(closed);
    else
      hand_closed_ = closed;
  }

  // GC / GO: an event at the current waypoint, or the initial hand state
  // when no waypoint exists yet.
  void grip(bool close) {
    hand_closed_ = close;
    if (program_.waypoints.empty())
      return;
    GripperEvent e;
    e.t = t_;
    e.waypoint = static_cast<int>(program_.waypoints.size()) - 1;
    e.action = close ? GripperAction::Close : GripperAction::Open;
    program_.events.push_back(e);
    t_ += kGripTime;
  }

  std::array<double, 5> current_unit_pose() const {
    return {m_to_mm(pose_.p_WT.x()), m_to_mm(pose_.p_WT.y()), m_to_mm(pose_.p_WT.z()),
            rad_to_deg(pose_.pitch), rad_to_deg(pose_.roll)};
  }

  void move_to_pose(const std::array<double, 5>& v, Motion motion, const std::string& what) {
    Pose5 target;
    target.p_WT = Vector3d(mm_to_m(v[0]), mm_to_m(v[1]), mm_to_m(v[2]));
    target.pitch = deg_to_rad(v[3]);
    target.roll = deg_to_rad(v[4]);
    const IkResult ik = solve_ik(model_, target, q_);
    if (!ik.ok())
      fail(what + " (" + format1(v[0]) + ", " + format1(v[1]) + ", " + format1(v[2]) + ", " +
           format1(v[3]) + ", " + format1(v[4]) + ") is out of reach: " + ik.message(model_));
    append(ik.q, target, motion);
  }

  void move_to_joints(const Joints& q, Motion motion) { append(q, tool_pose5(model_, q), motion); }

  // Appends a waypoint, advancing the clock by the nominal duration of the move.
  void append(const Joints& q, const Pose5& pose, Motion motion) {
    double joint_travel = 0;
    for (int j = 0; j < kNumJoints; ++j)
      joint_travel = std::max(joint_travel, std::abs(q[j] - q_[j]));
    const double tcp_travel = (pose.p_WT - pose_.p_WT).norm();
    const double steps = speed_ + 1;
    if (!program_.waypoints.empty())
      t_ += std::max(tcp_travel / (kTcpSpeedPerStep * steps),
                     joint_travel / (kJointSpeedPerStep * steps));
    Waypoint w;
    w.t = t_;
    w.q = q;
    w.pose = pose;
    w.opening = hand_closed_.value_or(false) ? 0.0 : model_.max_opening;
    w.motion = motion;
    program_.waypoints.push_back(w);
    q_ = q;
    pose_ = pose;
  }

  std::string file_;
  ImportOptions options_;
  RobotModel model_;
  Program program_;
  int line_ = 0;
  bool any_command_ = false;         ///< a non-blank line was run
  Joints q_{};                       ///< current joints [rad]
  Pose5 pose_;                       ///< current pose (as commanded)
  int speed_ = kDefaultSpeed;        ///< SP
  std::optional<bool> hand_closed_;  ///< unknown until the first GC / GO / flag
  double t_ = 0;                     ///< clock [s]
  std::array<std::optional<std::array<double, 5>>, kMaxDrivePositions + 1> positions_;  ///< mm, deg
};

}  // namespace

Program import_movemaster(const std::string& text, const std::string& file_name,
                          const ImportOptions& options) {
  DriveUnit unit(file_name, options);
  // Lines end in LF, CR LF or CR.
  int line_no = 0;
  size_t pos = 0;
  while (pos < text.size()) {
    const size_t end = text.find_first_of("\r\n", pos);
    ++line_no;
    unit.run_line(text.substr(pos, end == std::string::npos ? std::string::npos : end - pos),
                  line_no);
    if (end == std::string::npos)
      break;
    pos = end + 1;
    if (text[end] == '\r' && pos < text.size() && text[pos] == '\n')
      ++pos;
  }
  return unit.finish();
}

Program import_movemaster_file(const std::string& path, const ImportOptions& options) {
  return import_movemaster(read_text_file(path), path, options);
}

}  // namespace vdt
