#include "vdt/movemaster/drive_unit.hpp"

#include <algorithm>
#include <cmath>

#include "vdt/core/error.hpp"
#include "vdt/core/units.hpp"
#include "vdt/program/segment.hpp"

namespace vdt {

namespace {

/// Positions the unit holds.
constexpr int kPositions = 629;
/// Nesting of GS and RC (FORTRONIQ assumes 9 levels; no source gives a number).
constexpr size_t kMaxNesting = 9;
/// Largest tool length TL accepts [mm] (FORTRONIQ's assumption: 0..300).
constexpr double kMaxToolLengthMm = 300;
// GP's time counts in 0.1 s (shared/reference/rv-m1.md: GP s, h, t, t 0..99):
// ten a second (divided, so that t = 3 gives the double nearest 0.3 s).
constexpr double kGpTicksPerSecond = 10.0;
/// MC: one intermediate point per started 10 mm between positions.
constexpr double kContinuousStep = 0.010;
/// Label "past the end of the program".
constexpr int kEnd = -1;

std::string fmt1(double v) {
  return unit_number(v);
}

std::string pose_text(const DriveUnit::UnitPose& v) {
  // Appended piece by piece: GCC 12 warns falsely on "literal" + a temporary
  // string at -O3 (-Wrestrict, bug 105329).
  std::string s = "(";
  for (int k = 0; k < 5; ++k) {
    if (k > 0)
      s += ", ";
    s += fmt1(v[k]);
  }
  s += ')';
  return s;
}

Pose5 to_pose5(const DriveUnit::UnitPose& v) {
  Pose5 p;
  p.p_WT = Vector3d(mm_to_m(v[0]), mm_to_m(v[1]), mm_to_m(v[2]));
  p.pitch = deg_to_rad(v[3]);
  p.roll = deg_to_rad(v[4]);
  return p;
}

bool is_motion(const std::string& n) {
  static const char* names[] = {"NT", "OG", "DP", "IP", "MO", "MS", "MC",
                                "MA", "MT", "MP", "MJ", "DW", "GO", "GC"};
  return std::any_of(std::begin(names), std::end(names), [&](const char* m) { return n == m; });
}

bool is_read(const std::string& n) {
  return n == "WH" || n == "PR" || n == "LR" || n == "CR" || n == "DR" || n == "ER";
}

}  // namespace

DriveUnit::DriveUnit(const RobotModel& model, ArmDriver& arm, const DriveUnitOptions& options)
    : model_(model),
      arm_(arm),
      options_(options),
      q_(options.start),
      positions_(kPositions + 1),
      eprom_positions_(kPositions + 1) {
  // The unit's language moves the RV-M1 only (its pose form, its closed-form IK).
  if (!model.closed_form())
    throw InputError({model.source_path, 0, "robot"},
                     "the drive unit's language (MOVEMASTER) is the RV-M1's; " + model.name +
                         " is taught, verified and exported (csv, json, urscript) without it");
  if (options.power_on_tool_length >= 0)
    model_.dims.tool_length = options.power_on_tool_length;
}

UnitReply DriveUnit::fail(const UnitCommand& c, const std::string& what) {
  UnitReply r;
  r.error = true;
  r.message = what;
  r.error_line = c.file_line;
  error_ = true;
  return r;
}

const DriveUnit::Position* DriveUnit::defined(int n) const {
  return n >= 1 && n <= kPositions && positions_[n] ? &*positions_[n] : nullptr;
}

DriveUnit::UnitPose DriveUnit::current_pose() const {
  const Pose5 p = tool_pose5(model_, q_);
  return {round_to_tenth(m_to_mm(p.p_WT.x())), round_to_tenth(m_to_mm(p.p_WT.y())),
          round_to_tenth(m_to_mm(p.p_WT.z())), round_to_tenth(rad_to_deg(p.pitch)),
          round_to_tenth(rad_to_deg(p.roll))};
}

int DriveUnit::input_value() const {
  if (options_.inputs.empty())
    return 0;
  // The port shows the value the next ID / IN reads.
  return options_.inputs[std::min(next_input_, options_.inputs.size() - 1)];
}

UnitReply DriveUnit::execute(const UnitCommand& c) {
  // A numbered line goes into the program memory.
  if (c.label != 0) {
    if (error_)
      return {};
    stored_[c.label] = c;
    return {};
  }
  if (c.name.empty())
    return {};
  // In error mode only RS and the reading commands run.
  if (error_ && c.name != "RS" && !is_read(c.name))
    return {};
  if (c.name == "RN") {
    const int from = c.values.empty() ? 0 : static_cast<int>(c.values[0]);
    const int to = c.values.size() < 2 ? 0 : static_cast<int>(c.values[1]);
    has_run_ = true;
    return run_program(from, to);
  }
  return run(c);
}

UnitReply DriveUnit::run(const UnitCommand& c) {
  if (is_motion(c.name))
    return c.name == "GO" || c.name == "GC" ? run_hand_and_setup(c) : run_motion(c);
  if (is_read(c.name) || c.name == "RS" || c.name == "WR" || c.name == "TR" || c.name == "NW" ||
      c.name == "DL")
    return run_read(c);
  if (c.name == "ID" || c.name == "IN" || c.name == "OD" || c.name == "OT" || c.name == "OB")
    return run_io(c);
  if (c.name == "GP" || c.name == "GF" || c.name == "SP" || c.name == "TL" || c.name == "TI" ||
      c.name == "HO")
    return run_hand_and_setup(c);
  if (c.name == "SC" || c.name == "IC" || c.name == "DC" || c.name == "CP") {
    const int n = static_cast<int>(c.values[0]);
    if (c.name == "SC")
      counters_[n] = c.values.size() > 1 ? static_cast<long>(c.values[1]) : 0;
    else if (c.name == "IC")
      ++counters_[n];
    else if (c.name == "DC")
      --counters_[n];
    else
      register_ = counters_[n];
    return {};
  }
  if (c.name == "DA") {
    interrupt_.reset();
    return {};
  }
  if (c.name == "PA") {
    pallet_ = {static_cast<int>(c.values[0]), static_cast<int>(c.values[1]),
               static_cast<int>(c.values[2])};
    return {};
  }
  if (c.name == "PT")
    return fail(c,
                "PT: no public source defines the pallet's corner positions and counters; "
                "vdt does not model it");
  if (c.name == "ED" || c.name == "NX" || c.name == "RT" || c.name == "GT" || c.name == "GS" ||
      c.name == "RC" || c.name == "EQ" || c.name == "NE" || c.name == "LG" || c.name == "SM" ||
      c.name == "TB" || c.name == "EA")
    return fail(c, c.name + " runs only in a stored program (a numbered line)");
  return run_position(c);
}

std::string DriveUnit::check_roll(const UnitPose& v) const {
  // The unit refuses a roll outside J5's range (an error when moving, FORTRONIQ);
  // no source shows it wrapping the value.
  const double lo = rad_to_deg(model_.lower[4]), hi = rad_to_deg(model_.upper[4]);
  if (v[4] < lo - 1e-9 || v[4] > hi + 1e-9)
    return "roll " + fmt1(v[4]) + " deg outside J5's range [" + fmt1(lo) + ", " + fmt1(hi) + "]";
  return "";
}

UnitReply DriveUnit::move_to_joints(const UnitCommand& c, const Joints& q) {
  UnitMove m;
  m.from = q_;
  m.to = q;
  m.motion = Motion::Joint;
  m.duration = unit_joint_move_time(q_, q, speed_, &model_.joint_speed);
  m.file_line = c.file_line;
  m.command = c.name;
  const std::string why = arm_.move(m);
  if (!why.empty())
    return fail(c, c.name + ": " + why);
  q_ = q;
  return {};
}

std::optional<UnitMove> DriveUnit::plan_pose_move(const UnitCommand& c, const Joints& from,
                                                  const UnitPose& v, Motion motion, int points,
                                                  std::string& why) const {
  if (why = check_roll(v); !why.empty()) {
    why = c.name + " to " + pose_text(v) + ": " + why;
    return std::nullopt;
  }
  const Pose5 target = to_pose5(v);
  const IkResult ik = solve_ik(model_, target, from);
  if (!ik.ok()) {
    why = c.name + " to " + pose_text(v) + " is out of reach: " + ik.message(model_);
    return std::nullopt;
  }
  UnitMove m;
  m.from = from;
  m.to = ik.q;
  m.motion = motion;
  m.file_line = c.file_line;
  m.command = c.name;
  m.duration = unit_joint_move_time(from, ik.q, speed_, &model_.joint_speed);
  if (motion == Motion::Straight) {
    // The unit computes `points` intermediate points on the line (the one
    // motion rule, program/segment.hpp) and refuses the move when one of
    // them is out of reach.
    const MotionSegment line(model_, from, ik.q, Motion::Straight);
    for (int k = 1; k <= points; ++k) {
      const IkResult mid = line.at(static_cast<double>(k) / (points + 1));
      if (!mid.ok()) {
        why = c.name + ": intermediate point " + std::to_string(k) + " of " +
              std::to_string(points) + " is out of reach: " + mid.message(model_);
        return std::nullopt;
      }
      m.via.push_back(mid.q);
    }
    m.duration = unit_straight_move_time(
        from, ik.q, (target.p_WT - line.start_pose().p_WT).norm(), speed_,
        &model_.joint_speed);
  }
  return m;
}

UnitReply DriveUnit::carry_out(const UnitCommand& c, const UnitMove& m) {
  const std::string why = arm_.move(m);
  if (!why.empty())
    return fail(c, c.name + ": " + why);
  q_ = m.to;
  return {};
}

UnitReply DriveUnit::move_to_pose(const UnitCommand& c, const UnitPose& v, Motion motion,
                                  int points) {
  std::string why;
  const std::optional<UnitMove> m = plan_pose_move(c, q_, v, motion, points, why);
  if (!m)
    return fail(c, why);
  return carry_out(c, *m);
}

UnitReply DriveUnit::apply_hand_flag(const UnitCommand& c) {
  // "O" / "C" after a motion sets the hand before the arm moves (as vdt's
  // export writes the state the hand has on arrival).
  if (c.flag != 'O' && c.flag != 'C')
    return {};
  const bool close = c.flag == 'C';
  if (hand_closed_ && *hand_closed_ == close)
    return {};
  const bool first = !hand_closed_;
  hand_closed_ = close;
  arm_.grip(close, close ? grip_.start_time : model_.go_time, first);
  return {};
}

UnitReply DriveUnit::run_continuous(const UnitCommand& c) {
  // MC a, b: through a..b in order, straight between neighbours. The unit
  // checks every position and every intermediate point before the arm moves
  // (FORTRONIQ: "error II before the motion starts").
  const int n = static_cast<int>(c.values[0]), b = static_cast<int>(c.values[1]);
  const int dir = b >= n ? 1 : -1;
  for (int k = n; k != b + dir; k += dir)
    if (!defined(k))
      return fail(c, "MC: position " + std::to_string(k) + " is not defined");
  std::vector<UnitMove> moves;
  Joints from = q_;
  UnitPose at = current_pose();
  for (int k = n; k != b + dir; k += dir) {
    const UnitPose& v = positions_[k]->pose;
    const double d = mm_to_m(std::hypot(v[0] - at[0], v[1] - at[1], v[2] - at[2]));
    const int points = std::clamp(static_cast<int>(std::ceil(d / kContinuousStep)), 1, 99);
    std::string why;
    const std::optional<UnitMove> m = plan_pose_move(c, from, v, Motion::Straight, points, why);
    if (!m)
      return fail(c, why + " (position " + std::to_string(k) + "; the arm did not move)");
    moves.push_back(*m);
    from = m->to;
    at = v;
  }
  if (UnitReply r = apply_hand_flag(c); r.error)
    return r;
  for (size_t i = 0; i < moves.size(); ++i) {
    if (UnitReply r = carry_out(c, moves[i]); r.error)
      return r;
    last_position_ = n + dir * static_cast<int>(i);
  }
  return {};
}

UnitReply DriveUnit::run_motion(const UnitCommand& c) {
  const auto pos = [&](size_t k) { return static_cast<int>(c.values[k]); };
  if (c.name == "NT" || c.name == "OG")
    return move_to_joints(c, c.name == "NT" ? Joints{} : origin_);
  if (c.name == "MJ") {
    Joints q = q_;
    for (int j = 0; j < kNumJoints; ++j)
      q[j] += deg_to_rad(c.values[j]);
    for (int j = 0; j < kNumJoints; ++j)
      if (q[j] < model_.lower[j] - 1e-9 || q[j] > model_.upper[j] + 1e-9)
        return fail(c, "MJ takes " + model_.joint_names[j] + " to " + fmt1(rad_to_deg(q[j])) +
                           " deg, outside [" + fmt1(rad_to_deg(model_.lower[j])) + ", " +
                           fmt1(rad_to_deg(model_.upper[j])) + "]");
    return move_to_joints(c, q);
  }
  if (c.name == "MP")
    return move_to_pose(c, {c.values[0], c.values[1], c.values[2], c.values[3], c.values[4]},
                        Motion::Joint, 0);
  if (c.name == "DW") {
    UnitPose v = current_pose();
    for (int k = 0; k < 3; ++k)
      v[k] = round_to_tenth(v[k] + c.values[k]);
    return move_to_pose(c, v, Motion::Joint, 0);
  }
  // Motions to stored positions.
  int n = 0;
  if (c.name == "IP" || c.name == "DP")
    n = last_position_ + (c.name == "IP" ? 1 : -1);
  else
    n = pos(0);
  const Position* p = defined(n);
  if (!p)
    return fail(c, c.name + ": position " + std::to_string(n) + " is not defined");
  UnitPose target = p->pose;
  if (c.name == "MA" || c.name == "MT" || c.name == "MC") {
    if (c.name == "MA") {
      const Position* d = defined(pos(1));
      if (!d)
        return fail(c, "MA: position " + std::to_string(pos(1)) + " is not defined");
      for (int k = 0; k < 5; ++k)
        target[k] = round_to_tenth(target[k] + d->pose[k]);
    } else if (c.name == "MT") {
      // d mm along the approach axis of position n (+ forward): the arm faces
      // the position's azimuth.
      const Vector3d approach = tool_rotation(j1_for_azimuth(std::atan2(target[1], target[0])),
                                              deg_to_rad(target[3]), deg_to_rad(target[4]))
                                    .col(0);
      for (int k = 0; k < 3; ++k)
        target[k] = round_to_tenth(target[k] + c.values[1] * approach[k]);
    } else {
      return run_continuous(c);
    }
  }
  if (UnitReply r = apply_hand_flag(c); r.error)
    return r;
  const bool straight = c.name == "MS";
  UnitReply r = move_to_pose(c, target, straight ? Motion::Straight : Motion::Joint,
                             straight ? static_cast<int>(c.values[1]) : 0);
  if (!r.error)
    last_position_ = n;
  return r;
}

UnitReply DriveUnit::run_position(const UnitCommand& c) {
  const auto pos = [&](size_t k) { return static_cast<int>(c.values[k]); };
  if (c.name == "PD") {
    positions_[pos(0)] =
        Position{{c.values[1], c.values[2], c.values[3], c.values[4], c.values[5]}, grip_flag_};
    return {};
  }
  if (c.name == "HE") {
    positions_[pos(0)] = Position{current_pose(), hand_closed() ? 1 : 0};
    return {};
  }
  if (c.name == "PC") {
    const int a = pos(0), b = c.values.size() > 1 ? pos(1) : a;
    for (int k = std::min(a, b); k <= std::max(a, b); ++k)
      positions_[k].reset();
    return {};
  }
  // PL a, b (a = b), PX a, b (swap), SF a, b (a += b): both must be defined
  // (PL: b only).
  const int a = pos(0), b = pos(1);
  if (!defined(b) || (c.name != "PL" && !defined(a)))
    return fail(c, c.name + ": position " + std::to_string(defined(b) ? a : b) + " is not defined");
  if (c.name == "PL") {
    positions_[a] = positions_[b];
  } else if (c.name == "PX") {
    std::swap(positions_[a], positions_[b]);
  } else {
    for (int k = 0; k < 5; ++k)
      positions_[a]->pose[k] = round_to_tenth(positions_[a]->pose[k] + positions_[b]->pose[k]);
  }
  return {};
}

UnitReply DriveUnit::run_hand_and_setup(const UnitCommand& c) {
  if (c.name == "GO" || c.name == "GC") {
    hand_closed_ = c.name == "GC";
    arm_.grip(*hand_closed_, *hand_closed_ ? grip_.start_time : model_.go_time, false);
  } else if (c.name == "GP") {
    grip_.start_level = static_cast<int>(c.values[0]);
    grip_.retain_level = static_cast<int>(c.values[1]);
    grip_.start_time = std::max(c.values[2] / kGpTicksPerSecond, 0.0);
    arm_.grip_force(grip_);
  } else if (c.name == "GF") {
    grip_flag_ = static_cast<int>(c.values[0]);
  } else if (c.name == "SP") {
    speed_ = static_cast<int>(c.values[0]);
  } else if (c.name == "TI") {
    arm_.dwell(0.1 * c.values[0]);
  } else if (c.name == "HO") {
    origin_ = q_;
  } else if (c.name == "TL") {
    const double mm = c.values[0];
    if (mm < 0 || mm > kMaxToolLengthMm)
      return fail(c, "TL " + fmt1(mm) + " mm outside 0.." + fmt1(kMaxToolLengthMm));
    model_.dims.tool_length = mm_to_m(mm);
    arm_.tool_length(model_.dims.tool_length);
  }
  return {};
}

UnitReply DriveUnit::run_io(const UnitCommand& c) {
  if (c.name == "ID" || c.name == "IN") {
    if (!options_.inputs.empty()) {
      last_input_ = options_.inputs[std::min(next_input_, options_.inputs.size() - 1)];
      ++next_input_;
    }
    register_ = last_input_;
    return {};
  }
  if (c.name == "OB") {
    const long bit = 1L << static_cast<int>(c.values[0]);
    outputs_ = c.values[1] > 0 ? (outputs_ | bit) : (outputs_ & ~bit);
  } else {
    outputs_ = static_cast<long>(c.values[0]);
  }
  arm_.note(c.file_line, c.text + ": output port " + std::to_string(outputs_));
  return {};
}

UnitReply DriveUnit::run_read(const UnitCommand& c) {
  UnitReply r;
  const auto pose_answer = [](const UnitPose& v) {
    std::string s;
    for (int k = 0; k < 5; ++k) {
      if (k > 0)
        s += ',';
      s += unit_answer_number(v[k]);
    }
    return s;
  };
  if (c.name == "WH") {
    r.answer = pose_answer(current_pose());
  } else if (c.name == "PR") {
    // An undefined position is error mode II (FORTRONIQ); the empty answer
    // line is still sent, so a client waiting for it does not hang.
    const int n = static_cast<int>(c.values[0]);
    const Position* p = defined(n);
    if (!p) {
      r = fail(c, "PR: position " + std::to_string(n) + " is not defined");
      r.answer = std::string();
      return r;
    }
    r.answer = pose_answer(p->pose);
  } else if (c.name == "LR") {
    const auto it = stored_.find(static_cast<int>(c.values[0]));
    r.answer =
        it == stored_.end() ? std::string() : std::to_string(it->first) + " " + it->second.text;
  } else if (c.name == "CR") {
    r.answer = std::to_string(counters_[static_cast<int>(c.values[0])]);
  } else if (c.name == "DR") {
    r.answer = std::to_string(register_);
  } else if (c.name == "ER") {
    r.answer = std::to_string(error_state());
  } else if (c.name == "RS") {
    error_ = false;
  } else if (c.name == "WR") {
    eprom_stored_ = stored_;
    eprom_positions_ = positions_;
  } else if (c.name == "TR") {
    stored_ = eprom_stored_;
    positions_ = eprom_positions_;
  } else if (c.name == "NW") {
    stored_.clear();
    for (auto& p : positions_)
      p.reset();
  } else if (c.name == "DL") {
    const int a = static_cast<int>(c.values[0]);
    const int b = c.values.size() > 1 ? static_cast<int>(c.values[1]) : a;
    stored_.erase(stored_.lower_bound(std::min(a, b)), stored_.upper_bound(std::max(a, b)));
  }
  return r;
}

int DriveUnit::jump_target(int label, const UnitCommand& c, UnitReply& reply) const {
  if (stored_.count(label))
    return label;
  reply.error = true;
  reply.error_line = c.file_line;
  reply.message = c.text + ": line " + std::to_string(label) + " does not exist";
  return kEnd;
}

int DriveUnit::step_control(const UnitCommand& c, int next, UnitReply& reply) {
  const auto v = [&](size_t k) { return static_cast<long>(c.values[k]); };
  const std::string& n = c.name;
  if (n == "ED")
    return kEnd;
  if (n == "GT")
    return jump_target(static_cast<int>(v(0)), c, reply);
  if (n == "EQ" || n == "NE" || n == "LG" || n == "SM") {
    const bool jump = n == "EQ"   ? register_ == v(0)
                      : n == "NE" ? register_ != v(0)
                      : n == "LG" ? register_ > v(0)
                                  : register_ < v(0);
    return jump ? jump_target(static_cast<int>(v(1)), c, reply) : next;
  }
  if (n == "TB") {
    const bool on = (input_value() >> v(0)) & 1;
    return on == (v(1) > 0) ? jump_target(static_cast<int>(v(2)), c, reply) : next;
  }
  if (n == "EA") {
    interrupt_ = {static_cast<int>((v(0) + 1) * v(1)), static_cast<int>(v(2))};
    return next;
  }
  if (n == "GS" || n == "RC") {
    if (subroutines_.size() + loops_.size() >= kMaxNesting) {
      reply.error = true;
      reply.error_line = c.file_line;
      reply.message = c.text + ": more than " + std::to_string(kMaxNesting) + " nested GS / RC";
      return kEnd;
    }
    if (n == "RC") {
      loops_.push_back({c.label, v(0) - 1});
      return next;
    }
    subroutines_.push_back(next);
    return jump_target(static_cast<int>(v(0)), c, reply);
  }
  // RT / NX: back to the caller or the loop's first line.
  const bool rt = n == "RT";
  if (rt ? subroutines_.empty() : loops_.empty()) {
    reply.error = true;
    reply.error_line = c.file_line;
    reply.message = c.text + (rt ? " without GS" : " without RC");
    return kEnd;
  }
  if (rt) {
    const int back = subroutines_.back();
    subroutines_.pop_back();
    return back;
  }
  if (loops_.back().left > 0) {
    --loops_.back().left;
    const auto it = stored_.upper_bound(loops_.back().rc_label);
    return it == stored_.end() ? kEnd : it->first;
  }
  loops_.pop_back();
  return next;
}

int DriveUnit::step(std::map<int, UnitCommand>::const_iterator it, UnitReply& reply) {
  const UnitCommand& c = it->second;
  const auto after = std::next(it);
  const int next = after == stored_.end() ? kEnd : after->first;
  // EA: an input bit in the given state jumps once.
  if (interrupt_) {
    const int bit = std::abs(interrupt_->first) - 1;
    const bool want_on = interrupt_->first > 0;
    if ((((input_value() >> bit) & 1) != 0) == want_on) {
      const int line = interrupt_->second;
      interrupt_.reset();
      return jump_target(line, c, reply);
    }
  }
  if (c.name.empty())
    return next;
  static const char* control[] = {"ED", "GT", "EQ", "NE", "LG", "SM",
                                  "TB", "EA", "GS", "RC", "RT", "NX"};
  if (std::any_of(std::begin(control), std::end(control),
                  [&](const char* k) { return c.name == k; }))
    return step_control(c, next, reply);
  UnitReply r = run(c);
  if (r.error) {
    reply = r;
    return kEnd;
  }
  return next;
}

UnitReply DriveUnit::run_program(int from, int to) {
  UnitReply reply;
  subroutines_.clear();
  loops_.clear();
  auto it = from > 0 ? stored_.lower_bound(from) : stored_.begin();
  int label = it == stored_.end() ? kEnd : it->first;
  long steps = 0;
  int last_back_jump = 0;
  std::string last_back_text;
  while (label != kEnd && (to == 0 || label < to)) {
    if (++steps > options_.max_steps) {
      reply.error = true;
      reply.step_limit = true;
      const UnitCommand& at = stored_.at(last_back_jump ? last_back_jump : label);
      reply.error_line = at.file_line;
      reply.message = "the stored program ran " + std::to_string(options_.max_steps) +
                      " lines without ending (--max-steps): the loop at line " +
                      std::to_string(at.label) + " (" + at.text + ") does not end";
      error_ = true;
      return reply;
    }
    it = stored_.find(label);
    if (it == stored_.end())
      break;
    const int next = step(it, reply);
    if (reply.error) {
      error_ = true;
      return reply;
    }
    if (next != kEnd && next <= label) {
      last_back_jump = label;
      last_back_text = it->second.text;
    }
    label = next;
  }
  return reply;
}

}  // namespace vdt
