#include "vdt/experiment/operator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <random>

#include "vdt/core/units.hpp"
#include "vdt/robot/kinematics.hpp"
#include "vdt/world/collision.hpp"

namespace vdt::experiment {

double minimum_jerk(double tau) {
  const double x = std::clamp(tau, 0.0, 1.0);
  return x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
}

double reach_duration(double distance, double width, const OperatorOptions& options) {
  return options.fitts_a_s + options.fitts_b_s * std::log2(1.0 + std::max(0.0, distance) / width);
}

std::string operator_source(const OperatorOptions& o) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer,
                "vdt operator seed %llu (tracker %g mm %g deg, tremor %g mm, judgement %g mm%s)",
                static_cast<unsigned long long>(o.seed), o.tracker_noise_mm, o.tracker_noise_deg,
                o.tremor_mm, o.judgement_mm, o.aim_past_contacts ? ", aims past contacts" : "");
  return buffer;
}

namespace {

// ---------------------------------------------------------------- random numbers

// SplitMix64: derives independent stream seeds from the one seed.
uint64_t splitmix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Draws from a mt19937_64 with portable arithmetic (std::normal_distribution
// differs between standard libraries; the generator itself is specified).
class Random {
 public:
  explicit Random(uint64_t seed) : engine_(seed) {}
  // Uniform in (0, 1].
  double uniform() { return (static_cast<double>(engine_() >> 11) + 1.0) * 0x1.0p-53; }
  // Standard normal (Box-Muller, one value per pair of uniforms).
  double normal() {
    const double r = std::sqrt(-2.0 * std::log(uniform()));
    return r * std::cos(2.0 * kPi * uniform());
  }

 private:
  std::mt19937_64 engine_;
};

// Stream numbers: each noise source has its own generator, so turning one off
// leaves the others' draws unchanged.
enum Stream : uint64_t { kJudgementStream = 1, kTrackerStream = 2, kTremorStream = 3 };

// ---------------------------------------------------------------- constants of the operator

constexpr double kMm = 1e-3;
constexpr double kFlexOpen = 0.1;      // a relaxed hand
constexpr double kFlexClosed = 0.9;    // gripping the robot's hand
constexpr double kFlexRampTime = 0.5;  // closing or opening the hand [s]
constexpr double kClearance = 0.020;   // transit: everything held or open clears tops by this [m]
constexpr double kTransportWidth = 0.010;  // Fitts target width of a transport [m]
constexpr double kPreciseWidth = 0.002;    // Fitts target width of a grasp, placement, push [m]
constexpr double kRotationRadius = 0.10;   // a turn of 1 rad counts as a reach of this [m]
constexpr double kSettleTime = 0.3;        // pause after a reach before acting [s]
constexpr double kFingerTipClearance =
    0.003;                              // lowest finger corner above the table at a grasp [m]
constexpr double kPlaceGap = 0.002;     // a part is let go this far above its support [m]
constexpr double kSlideLift = 0.005;    // a part pushed along the table is lifted this much [m]
constexpr double kPreContact = 0.015;   // the push towards faces starts this far from them [m]
constexpr double kInsertGrip = 0.010;   // a shaft is gripped this far below its top [m]
constexpr double kReachMargin = 0.005;  // poses must stay reachable this much further out [m]
constexpr double kGripMargin = 0.3;     // extra wait for the gripper [s]

// Palm on the robot's hand: the palm lies on the hand's back (its +z face),
// 2 mm into it so the boxes touch, centred over the hand's length.
Isometry3d palm_in_flange() {
  return make_pose(Vector3d(0.0325, 0, 0.031));
}

double wrap_period(double a, double period) {
  return a - period * std::floor(a / period + 0.5);
}

// Yaw [rad] of a horizontal direction.
double yaw_of(const Vector3d& v) {
  return std::atan2(v.y(), v.x());
}

// World position of an object's top-face centre (objects stand upright).
Vector3d top_centre(const SceneObject& o, const Isometry3d& X_WO) {
  return X_WO * Vector3d(0, 0, o.height());
}

bool upright(const Isometry3d& X_WO) {
  return X_WO.linear().col(2).z() > 1.0 - 1e-9;
}

// ---------------------------------------------------------------- the planner

class Planner {
 public:
  Planner(const Scene& scene, const RobotModel& robot, const OperatorOptions& options)
      : scene_(scene),
        robot_(robot),
        options_(options),
        judgement_(splitmix64(options.seed ^ kJudgementStream)),
        world_(robot, scene.objects),
        rules_(robot, world_) {
    if (!(options.rate_hz > 0))
      bad("rate_hz", options.rate_hz, "must be positive");
    if (options.tracker_noise_mm < 0)
      bad("tracker_noise_mm", options.tracker_noise_mm, "must be >= 0");
    if (options.tracker_noise_deg < 0)
      bad("tracker_noise_deg", options.tracker_noise_deg, "must be >= 0");
    if (options.tremor_mm < 0)
      bad("tremor_mm", options.tremor_mm, "must be >= 0");
    if (options.judgement_mm < 0)
      bad("judgement_mm", options.judgement_mm, "must be >= 0");
    if (!(options.tremor_low_hz > 0 && options.tremor_high_hz >= options.tremor_low_hz))
      bad("tremor_low_hz", options.tremor_low_hz, "needs 0 < tremor_low_hz <= tremor_high_hz");
    if (!(options.grip_speed_mm_s > 0))
      bad("grip_speed_mm_s", options.grip_speed_mm_s, "must be positive");
    frames_.resize(robot_);
    for (const SceneObject& o : scene_.objects)
      believed_.push_back(o.X_WO);
    q_ = scene_.initial_joints;
    X_WT_ = tool_pose(robot_, q_);
    // The palm is put on the robot's hand, so the tool in the palm is known.
    const Isometry3d X_WP0 = X_WT_ * robot_.X_FT().inverse() * palm_in_flange();
    X_PT_ = X_WP0.inverse() * X_WT_;
    X_WP_ = X_WP0;
    const Component& finger = robot_.components[robot_.finger_index[0]];
    finger_half_height_ = finger.geometry.empty() ? 0.010 : 0.5 * finger.geometry.front().size.z();
    finger_length_ = finger.geometry.empty() ? 0.045 : finger.geometry.front().size.x();
  }

  OperatorPlan run() {
    // Recognise the task from the goals.
    if (scene_.goals.empty())
      fail("goals", "the scene states no goal, so the operator has no task");
    const GoalType type = scene_.goals.front().type;
    for (const Goal& g : scene_.goals)
      if (g.type != type || (type != GoalType::OnTopOf && scene_.goals.size() > 1))
        fail("goals",
             "the operator plans a chain of \"on_top_of\" goals, or one \"touching\" or "
             "one \"inside\" goal, not this mix");
    begin();
    switch (type) {
      case GoalType::OnTopOf:
        result_.task = "on_top_of";
        stack();
        break;
      case GoalType::Touching:
        result_.task = "touching";
        push_into(scene_.goals.front());
        break;
      case GoalType::Inside:
        result_.task = "inside";
        insert(scene_.goals.front());
        break;
      case GoalType::At:
        fail("goals[0].type", "the operator cannot plan an \"at\" goal");
    }
    finish();
    result_.X_PT = X_PT_;
    add_noise();
    return std::move(result_);
  }

 private:
  // ------------------------------------------------------------ errors

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw InputError({scene_.source, 0, field}, what);
  }
  [[noreturn]] static void bad(const std::string& field, double value, const std::string& what) {
    throw InputError({"operator options", 0, field}, "value " + std::to_string(value) + " " + what);
  }
  std::string mm(const Vector3d& p) const {
    char b[96];
    std::snprintf(b, sizeof b, "(%.1f, %.1f, %.1f) mm", m_to_mm(p.x()), m_to_mm(p.y()),
                  m_to_mm(p.z()));
    return b;
  }

  // ------------------------------------------------------------ motion primitives

  void emit(double flex, bool close = false, bool open = false) {
    PlannedSample s;
    s.t = static_cast<double>(++sample_index_) / options_.rate_hz;
    s.X_WP = X_WP_;
    s.flex = flex;
    s.grip_close = close;
    s.grip_open = open;
    result_.plan.push_back(s);
  }

  void hold(double seconds) {
    const int n = std::max(1, static_cast<int>(std::lround(seconds * options_.rate_hz)));
    for (int i = 0; i < n; ++i)
      emit(flex_);
  }

  // A minimum-jerk reach of the palm (position straight, orientation by slerp).
  void reach_palm(const Isometry3d& X_WP_goal, double width) {
    const Isometry3d from = X_WP_;
    const double angle = rotation_angle_between(from.linear(), X_WP_goal.linear());
    const double distance =
        (X_WP_goal.translation() - from.translation()).norm() + kRotationRadius * angle;
    const double duration = reach_duration(distance, width, options_);
    const int n = std::max(1, static_cast<int>(std::lround(duration * options_.rate_hz)));
    const Quaterniond q0(from.linear()), q1(X_WP_goal.linear());
    for (int i = 1; i <= n; ++i) {
      const double s = minimum_jerk(static_cast<double>(i) / n);
      X_WP_.translation() = from.translation() + s * (X_WP_goal.translation() - from.translation());
      X_WP_.linear() = q0.slerp(s, q1).toRotationMatrix();
      emit(flex_);
    }
    X_WP_ = X_WP_goal;
  }

  // Reaches so that the bound tool goes to X_WT (palm = X_WT * X_PT^-1).
  void reach_tool(const Isometry3d& X_WT, const Joints& q, double width) {
    reach_palm(X_WT * X_PT_.inverse(), width);
    X_WT_ = X_WT;
    q_ = q;
    hold(kSettleTime);
  }

  // Bends every finger to `to` along a minimum-jerk ramp.
  void ramp_flex(double to) {
    const double from = flex_;
    const int n = std::max(1, static_cast<int>(std::lround(kFlexRampTime * options_.rate_hz)));
    for (int i = 1; i <= n; ++i) {
      flex_ = from + minimum_jerk(static_cast<double>(i) / n) * (to - from);
      emit(flex_);
    }
    flex_ = to;
  }

  void press(bool close) { emit(flex_, close, !close); }

  // ------------------------------------------------------------ kinematics and checks

  struct ToolTarget {
    Isometry3d X_WT;
    Joints q;
  };

  // The exact tool pose the arm takes for a TCP position, pitch and roll, or
  // nothing when it is out of reach (also `kReachMargin` further out).
  std::optional<ToolTarget> tool_at(const Vector3d& p_WT, double pitch, double roll) const {
    const IkResult ik = solve_ik(robot_, Pose5{p_WT, pitch, roll}, q_);
    if (!ik.ok())
      return std::nullopt;
    Vector3d out(p_WT.x(), p_WT.y(), 0);
    if (out.norm() > 1e-9) {
      out = out.normalized() * kReachMargin;
      if (!solve_ik(robot_, Pose5{p_WT + out, pitch, roll}, q_).ok())
        return std::nullopt;
    }
    return ToolTarget{tool_pose(robot_, ik.q), ik.q};
  }

  // Whether the arm at q (gripper `opening`), holding `held` at X_TO, is free
  // of the objects where the operator believes them.
  bool free_at(const Joints& q, double opening, int held, const Isometry3d& X_TO) {
    forward_kinematics(robot_, q, opening, frames_);
    world_.set_robot(frames_);
    for (size_t i = 0; i < believed_.size(); ++i)
      world_.set_pose(world_.object_body(static_cast<int>(i)), believed_[i]);
    if (held >= 0)
      world_.set_pose(world_.object_body(held), frames_.X_WT * X_TO);
    return !rules_.first_collision(world_, held).has_value();
  }

  // Height of the highest object top, except `skip`.
  double highest_top(int skip) const {
    double z = 0;
    for (size_t i = 0; i < believed_.size(); ++i)
      if (static_cast<int>(i) != skip)
        z = std::max(z, top_centre(scene_.objects[i], believed_[i]).z());
    return z;
  }

  // The lowest finger corner below the TCP at this pitch [m].
  double finger_drop(double pitch) const { return finger_half_height_ * std::abs(std::cos(pitch)); }

  // A judgement offset: horizontal, RMS judgement_mm over both axes.
  Vector3d judge() {
    const double sigma = mm_to_m(options_.judgement_mm) / std::sqrt(2.0);
    const Eigen::Vector2d e(sigma * judgement_.normal(), sigma * judgement_.normal());
    result_.judgement_offsets.push_back(e);
    return Vector3d(e.x(), e.y(), 0);
  }

  // Closing axis y_T of the tool facing p at this pitch and roll, in W.
  static Vector3d closing_axis(const Vector3d& p, double pitch, double roll) {
    const double j1 = j1_for_azimuth(std::atan2(p.y(), p.x()));
    return tool_rotation(j1, pitch, roll).col(1);
  }

  // Rolls [rad] that grip object `i` squarely at this pitch, best first, with
  // the width across the fingers for each.
  std::vector<std::pair<double, double>> grip_rolls(int i, const Vector3d& p, double pitch) const {
    const SceneObject& o = scene_.objects[i];
    std::vector<std::pair<double, double>> out;
    const bool down = std::abs(pitch + kPi / 2) < 1e-9;
    if (o.shape == ObjectShape::Cylinder) {
      out.push_back({0.0, 2 * o.radius});
      if (down)
        out.push_back({kPi / 2, 2 * o.radius});
      return out;
    }
    const Vector3d x_O = believed_[i].linear().col(0);
    const double a0 = yaw_of(closing_axis(p, pitch, 0.0));
    const double a1 = yaw_of(closing_axis(p, pitch, 0.01));
    const double sign = wrap_angle(a1 - a0) > 0 ? 1.0 : -1.0;
    // Rolls that line the closing axis up with the object's x axis (mod 90 deg).
    const double base = sign * wrap_period(yaw_of(x_O) - a0, kPi / 2);
    const std::vector<double> candidates =
        down ? std::vector<double>{base, base + kPi / 2, base - kPi / 2, wrap_angle(base + kPi)}
             : std::vector<double>{0.0, kPi};
    for (double roll : candidates) {
      const Vector3d y_T = closing_axis(p, pitch, roll);
      if (std::abs(y_T.z()) > 1e-6)
        continue;
      const double along_x = std::abs(y_T.dot(x_O));
      if (along_x > std::cos(deg_to_rad(1.0)))
        out.push_back({roll, o.size.x()});
      else if (along_x < std::sin(deg_to_rad(1.0)))
        out.push_back({roll, o.size.y()});
    }
    std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
      return std::abs(a.first) < std::abs(b.first);
    });
    return out;
  }

  // ------------------------------------------------------------ pick and place

  struct Grasp {
    double pitch = 0, roll = 0, width = 0;
    ToolTarget above, at;
    Isometry3d X_TO = Isometry3d::Identity();
    double grip_height = 0;  // TCP above the object's bottom [m]
  };

  // The tool pose that puts the held object's bottom centre at p_WO (iterating
  // the arm's azimuth, which depends on the tool position).
  std::optional<ToolTarget> tool_for_object(const Vector3d& p_WO, double pitch, double roll,
                                            const Isometry3d& X_TO) const {
    Vector3d p_WT = p_WO - X_TO.translation();
    for (int k = 0; k < 8; ++k) {
      const double j1 = j1_for_azimuth(std::atan2(p_WT.y(), p_WT.x()));
      p_WT = p_WO - tool_rotation(j1, pitch, roll) * X_TO.translation();
    }
    return tool_at(p_WT, pitch, roll);
  }

  // Candidate grasps of object i (judgement offset e), steepest first; the
  // caller checks the placement with `place_ok`.
  template <typename PlaceOk>
  Grasp choose_grasp(int i, const Vector3d& e, double grip_height_override, PlaceOk&& place_ok) {
    const SceneObject& o = scene_.objects[i];
    if (!o.movable)
      fail("goals", "object \"" + o.name + "\" is not movable");
    if (!upright(believed_[i]))
      fail("goals", "object \"" + o.name + "\" does not stand upright");
    const Vector3d p_O = believed_[i].translation();
    for (int pitch_deg = -90; pitch_deg <= -45; pitch_deg += 5) {
      const double pitch = deg_to_rad(pitch_deg);
      const double drop = finger_drop(pitch);
      double g = std::max(kFingerTipClearance + drop, o.height() - (finger_length_ - 0.005));
      if (grip_height_override > 0)
        g = std::max(g, grip_height_override);
      const Vector3d p_grasp = p_O + e + Vector3d(0, 0, g);
      for (const auto& [roll, width] : grip_rolls(i, p_grasp, pitch)) {
        if (width > robot_.max_opening - 0.004)
          continue;
        Grasp c;
        c.pitch = pitch;
        c.roll = roll;
        c.width = width;
        c.grip_height = g;
        const auto at = tool_at(p_grasp, pitch, roll);
        const Vector3d p_above(p_grasp.x(), p_grasp.y(), highest_top(-1) + kClearance + drop);
        const auto above = tool_at(p_above, pitch, roll);
        if (!at || !above)
          continue;
        // The open gripper comes down free of everything (checked at a few heights).
        bool free = true;
        for (int k = 0; k <= 4 && free; ++k) {
          const Vector3d p = p_grasp + (p_above - p_grasp) * (k / 4.0);
          const auto t = tool_at(p, pitch, roll);
          free = t && free_at(t->q, robot_.max_opening, -1, Isometry3d::Identity());
        }
        if (!free)
          continue;
        c.at = *at;
        c.above = *above;
        c.X_TO = at->X_WT.inverse() * believed_[i];
        if (place_ok(c))
          return c;
      }
    }
    fail("goals", "no pitch between -90 and -45 deg reaches object \"" + o.name + "\" at " +
                      mm(p_O) + " and its goal free of collisions");
  }

  // Lifts straight up to z (if lower), then goes to above p (at z).
  void transit(const Vector3d& p, double z, double pitch, double roll,
               double width = kTransportWidth) {
    if (X_WT_.translation().z() < z - 1e-9) {
      Vector3d up = X_WT_.translation();
      up.z() = z;
      const Pose5 now = tool_pose5(robot_, q_);
      const auto t = tool_at(up, now.pitch, now.roll);
      if (!t)
        fail("goals", "cannot lift the tool to " + mm(up));
      reach_tool(t->X_WT, t->q, kTransportWidth);
    }
    go(Vector3d(p.x(), p.y(), z), pitch, roll, width);
  }

  void go(const Vector3d& p_WT, double pitch, double roll, double width) {
    const auto t = tool_at(p_WT, pitch, roll);
    if (!t)
      fail("goals", "the tool cannot reach " + mm(p_WT));
    reach_tool(t->X_WT, t->q, width);
  }

  void go_exact(const ToolTarget& t, double width) { reach_tool(t.X_WT, t.q, width); }

  // Grasp: above, down, close, wait for the fingers; the part is then held.
  void pick(int i, const Grasp& c) {
    transit(c.above.X_WT.translation(), c.above.X_WT.translation().z(), c.pitch, c.roll);
    go_exact(c.at, kPreciseWidth);
    press(true);
    hold((robot_.max_opening - c.width) / mm_to_m(options_.grip_speed_mm_s) + kGripMargin);
    held_ = i;
    X_TO_ = c.X_TO;
    result_.pitches.push_back(c.pitch);
  }

  // Let go: open, wait for the fingers, note where the part now is.
  void release(const Isometry3d& X_WO_believed, double width) {
    press(false);
    hold((robot_.max_opening - width) / mm_to_m(options_.grip_speed_mm_s) + kGripMargin);
    believed_[held_] = X_WO_believed;
    held_ = -1;
  }

  // Transit height of the tool [m] with a held part (its bottom clears the
  // tops) or with the open gripper.
  double transit_z(double pitch) const {
    if (held_ >= 0)
      return highest_top(held_) + kClearance - (X_WT_ * X_TO_).translation().z() +
             X_WT_.translation().z();
    return highest_top(-1) + kClearance + finger_drop(pitch);
  }

  // ------------------------------------------------------------ the tasks

  void begin() {
    // The hand comes from 100 mm above the robot's hand, relaxed, and grips it.
    const Isometry3d X_WP_on = X_WP_;
    X_WP_.translation().z() += 0.100;
    flex_ = kFlexOpen;
    hold(0.3);
    reach_palm(X_WP_on, kTransportWidth);
    hold(kSettleTime);
    ramp_flex(kFlexClosed);
    hold(kSettleTime);
  }

  void finish() {
    // Let go of the robot's hand and take the hand away.
    ramp_flex(kFlexOpen);
    hold(0.2);
    Isometry3d away = X_WP_;
    away.translation().z() += 0.100;
    reach_palm(away, kTransportWidth);
    hold(0.3);
  }

  // A chain of "on_top_of": each part goes on its support once the support
  // will not move any more.
  void stack() {
    std::vector<const Goal*> pending;
    for (const Goal& g : scene_.goals)
      pending.push_back(&g);
    while (!pending.empty()) {
      auto ready = std::find_if(pending.begin(), pending.end(), [&](const Goal* g) {
        return std::none_of(pending.begin(), pending.end(),
                            [&](const Goal* h) { return h->object == g->support; });
      });
      if (ready == pending.end())
        fail("goals", "the \"on_top_of\" goals form a cycle");
      const Goal& g = **ready;
      pending.erase(ready);
      place_on(scene_.find(g.object), scene_.find(g.support));
    }
  }

  void place_on(int i, int support) {
    const SceneObject& s = scene_.objects[support];
    if (!upright(believed_[support]))
      fail("goals", "support \"" + s.name + "\" does not stand upright");
    const Vector3d e_grasp = judge();
    const Vector3d e_place = judge();
    // Where the part goes: its bottom on the support's top (as the operator
    // sees them), off by the judgement, let go a little above.
    const Vector3d p_target = top_centre(s, believed_[support]) + e_place;
    const Vector3d p_release = p_target + Vector3d(0, 0, kPlaceGap);
    std::optional<ToolTarget> place, place_above;
    const Grasp c = choose_grasp(i, e_grasp, -1, [&](const Grasp& g) {
      place = tool_for_object(p_release, g.pitch, g.roll, g.X_TO);
      if (!place)
        return false;
      const Vector3d up(place->X_WT.translation().x(), place->X_WT.translation().y(),
                        highest_top(i) + kClearance + g.grip_height);
      place_above = tool_at(up, g.pitch, g.roll);
      return place_above && free_at(place->q, g.width, i, g.X_TO) &&
             free_at(place_above->q, g.width, i, g.X_TO);
    });
    pick(i, c);
    transit(place_above->X_WT.translation(), transit_z(c.pitch), c.pitch, c.roll);
    go_exact(*place, kPreciseWidth);
    Isometry3d X_WO = place->X_WT * c.X_TO;
    X_WO.translation().z() = p_target.z();
    release(X_WO, c.width);
    transit(place->X_WT.translation(), transit_z(c.pitch), c.pitch, c.roll);
  }

  // "touching": carry the part next to the faces it must touch, then push it
  // towards them (past them when aiming past contacts).
  void push_into(const Goal& goal) {
    const int i = scene_.find(goal.object);
    const SceneObject& o = scene_.objects[i];
    if (o.shape != ObjectShape::Box)
      fail("goals[0].object", "the operator pushes boxes only");
    const Vector3d e_grasp = judge();
    // The target: the part turned like the first face's object, moved against each face.
    const int first = scene_.find(goal.with.front());
    const Matrix3d R_Wf = believed_[first].linear();
    const double period = std::abs(o.size.x() - o.size.y()) < 1e-9 ? kPi / 2 : kPi;
    const double yaw_target =
        yaw_of(believed_[i].linear().col(0)) +
        wrap_period(yaw_of(R_Wf.col(0)) - yaw_of(believed_[i].linear().col(0)), period);
    const Matrix3d R_WO_target = rot_z(yaw_target);
    Vector3d p = believed_[i].translation();
    p.z() += kSlideLift;
    std::vector<Vector3d> normals;  // outward normals of the faces touched
    for (int pass = 0; pass < 3; ++pass) {
      normals.clear();
      for (const std::string& name : goal.with) {
        const int w = scene_.find(name);
        const SceneObject& wo = scene_.objects[w];
        if (wo.shape != ObjectShape::Box || !upright(believed_[w]))
          fail("goals[0].with", "object \"" + name + "\" must be an upright box");
        if (wo.height() <= kSlideLift + 0.005)
          fail("goals[0].with", "object \"" + name + "\" is too low to push against");
        const Isometry3d& X_Ww = believed_[w];
        const Vector3d rel = X_Ww.linear().transpose() * (p - X_Ww.translation());
        const int k = std::abs(rel.x()) / wo.size.x() > std::abs(rel.y()) / wo.size.y() ? 0 : 1;
        const Vector3d n = (rel[k] > 0 ? 1.0 : -1.0) * X_Ww.linear().col(k);
        const double half_part = 0.5 * (std::abs(n.dot(R_WO_target.col(0))) * o.size.x() +
                                        std::abs(n.dot(R_WO_target.col(1))) * o.size.y());
        const double along = (p - X_Ww.translation()).dot(n);
        p += (0.5 * wo.size[k] + half_part - along) * n;
        normals.push_back(n);
      }
    }
    Vector3d away = Vector3d::Zero();
    for (const Vector3d& n : normals)
      away += n;
    Vector3d p_pre = p + kPreContact * away;
    Vector3d p_aim = p + judge();
    if (options_.aim_past_contacts)
      p_aim -= mm_to_m(options_.aim_past_mm) * away;

    std::optional<ToolTarget> pre, aim, pre_above;
    double roll_target = 0;
    const Grasp c = choose_grasp(i, e_grasp, -1, [&](const Grasp& g) {
      // The roll at the goal that turns the part to yaw_target.
      double roll = g.roll;
      for (int k = 0; k < 4; ++k) {
        const auto t = tool_for_object(p_pre, g.pitch, roll, g.X_TO);
        if (!t)
          return false;
        const double yaw = yaw_of((t->X_WT * g.X_TO).linear().col(0));
        const auto t2 = tool_for_object(p_pre, g.pitch, roll + 0.01, g.X_TO);
        if (!t2)
          return false;
        const double rate = wrap_angle(yaw_of((t2->X_WT * g.X_TO).linear().col(0)) - yaw) / 0.01;
        roll = wrap_angle(roll + wrap_period(yaw_target - yaw, period) / rate);
      }
      roll_target = roll;
      pre = tool_for_object(p_pre, g.pitch, roll, g.X_TO);
      aim = tool_for_object(p_aim, g.pitch, roll, g.X_TO);
      if (!pre || !aim)
        return false;
      const Vector3d up(pre->X_WT.translation().x(), pre->X_WT.translation().y(),
                        highest_top(i) + kClearance + g.grip_height);
      pre_above = tool_at(up, g.pitch, roll);
      return pre_above && free_at(pre->q, g.width, i, g.X_TO) &&
             free_at(pre_above->q, g.width, i, g.X_TO);
    });
    pick(i, c);
    transit(pre_above->X_WT.translation(), transit_z(c.pitch), c.pitch, roll_target);
    go_exact(*pre, kTransportWidth);
    go_exact(*aim, kPreciseWidth);
    hold(0.3);
    // Set the part down (1 mm above the table) before letting go, as a person would.
    if (const auto down = tool_for_object(p_aim - Vector3d(0, 0, kSlideLift - 0.001), c.pitch,
                                          roll_target, c.X_TO))
      go_exact(*down, kPreciseWidth);
    Isometry3d X_WO = aim->X_WT * c.X_TO;
    X_WO.translation() = p + Vector3d(0, 0, -kSlideLift);
    release(X_WO, c.width);
    transit(aim->X_WT.translation(), transit_z(c.pitch), c.pitch, roll_target);
  }

  // "inside": carry the shaft over the hole, line it up by eye (re-aiming
  // until the auxiliary lines would cross), lower it in, let go.
  void insert(const Goal& goal) {
    const int i = scene_.find(goal.object);
    const int h = scene_.find(goal.hole);
    const SceneObject& o = scene_.objects[i];
    const SceneObject& block = scene_.objects[h];
    if (o.shape != ObjectShape::Cylinder)
      fail("goals[0].object", "the operator inserts cylinders only");
    if (!upright(believed_[h]))
      fail("goals[0].hole", "the hole must point straight up");
    if (2 * o.radius >= 2 * block.hole_radius)
      fail("goals[0].object",
           "\"" + o.name + "\" is wider than the hole of \"" + block.name + "\"");
    const Vector3d mouth = top_centre(block, believed_[h]);
    const Vector3d e_grasp = judge();
    const double g_insert = o.height() - kInsertGrip;
    // Over the hole: the shaft's bottom clears the block's top.
    std::optional<ToolTarget> over, down;
    Vector3d e = judge();
    const auto plan_over = [&](const Grasp& g, const Vector3d& off) {
      const Vector3d bottom_over = mouth + off + Vector3d(0, 0, kClearance);
      const Vector3d bottom_down =
          mouth + off + Vector3d(0, 0, kFingerTipClearance - g.grip_height);
      over = tool_for_object(bottom_over, g.pitch, g.roll, g.X_TO);
      down = tool_for_object(bottom_down, g.pitch, g.roll, g.X_TO);
      return over && down && free_at(over->q, g.width, i, g.X_TO);
    };
    const Grasp c = choose_grasp(i, e_grasp, g_insert, [&](const Grasp& g) {
      return std::abs(g.pitch + kPi / 2) < 1e-9 && plan_over(g, e);
    });
    pick(i, c);
    transit(over->X_WT.translation(), std::max(transit_z(c.pitch), over->X_WT.translation().z()),
            c.pitch, c.roll);
    go_exact(*over, kPreciseWidth);
    // The operator sees whether the lines cross; if not it aims again.
    for (int k = 0; k < options_.max_corrections && e.norm() > mm_to_m(options_.aux_capture_mm);
         ++k) {
      e = judge();
      if (!plan_over(c, e))
        fail("goals[0].hole", "the hole of \"" + block.name + "\" is out of reach");
      go_exact(*over, kPreciseWidth);
    }
    go_exact(*down, kPreciseWidth);
    Isometry3d X_WO = believed_[h];
    X_WO.linear() = (down->X_WT * c.X_TO).linear();
    X_WO.translation() =
        believed_[h].translation() + Vector3d(0, 0, block.height() - block.hole_depth);
    release(X_WO, c.width);
    transit(down->X_WT.translation(), transit_z(c.pitch), c.pitch, c.roll);
  }

  // ------------------------------------------------------------ the noise model

  void add_noise() {
    Random tracker(splitmix64(options_.seed ^ kTrackerStream));
    Random tremor_random(splitmix64(options_.seed ^ kTremorStream));
    // Tremor: per axis a sum of kComponents sinusoids with frequencies uniform
    // in the band and uniform phases, scaled to the RMS asked for.
    constexpr int kComponents = 8;
    std::array<std::array<double, kComponents>, 3> frequency{}, phase{};
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < kComponents; ++k) {
        frequency[a][k] =
            options_.tremor_low_hz +
            (options_.tremor_high_hz - options_.tremor_low_hz) * tremor_random.uniform();
        phase[a][k] = 2 * kPi * tremor_random.uniform();
      }
    const double amplitude = mm_to_m(options_.tremor_mm) * std::sqrt(2.0 / kComponents);
    const double sigma_p = mm_to_m(options_.tracker_noise_mm);
    const double sigma_r = deg_to_rad(options_.tracker_noise_deg);
    result_.trace.reserve(result_.plan.size());
    for (const PlannedSample& s : result_.plan) {
      hand::HandSample h;
      h.t = s.t;
      Vector3d shake = Vector3d::Zero();
      for (int a = 0; a < 3; ++a)
        for (int k = 0; k < kComponents; ++k)
          shake[a] += amplitude * std::sin(2 * kPi * frequency[a][k] * s.t + phase[a][k]);
      Vector3d noise_p, noise_r;
      for (int a = 0; a < 3; ++a)
        noise_p[a] = sigma_p * tracker.normal();
      for (int a = 0; a < 3; ++a)
        noise_r[a] = sigma_r * tracker.normal();
      h.X_WP = s.X_WP;
      h.X_WP.translation() += shake + noise_p;
      if (noise_r.norm() > 0)
        h.X_WP.linear() =
            Eigen::AngleAxisd(noise_r.norm(), noise_r.normalized()).toRotationMatrix() *
            s.X_WP.linear();
      h.flex_count = hand::kFingerCount;
      for (int f = 0; f < hand::kFingerCount; ++f)
        h.flex[f] = s.flex;
      h.grip_close = s.grip_close;
      h.grip_open = s.grip_open;
      result_.trace.push_back(h);
    }
  }

  const Scene& scene_;
  const RobotModel& robot_;
  OperatorOptions options_;
  Random judgement_;
  CollisionWorld world_;
  RobotCollisionRules rules_;
  RobotFrames frames_;
  std::vector<Isometry3d> believed_;          // where the operator sees the objects
  Joints q_{};                                // the arm's joints in the plan
  Isometry3d X_WT_ = Isometry3d::Identity();  // planned tool pose
  Isometry3d X_PT_ = Isometry3d::Identity();
  Isometry3d X_WP_ = Isometry3d::Identity();  // planned palm pose
  double flex_ = kFlexOpen;
  int held_ = -1;
  Isometry3d X_TO_ = Isometry3d::Identity();
  double finger_half_height_ = 0.010;
  double finger_length_ = 0.045;
  long sample_index_ = 0;
  OperatorPlan result_;
};

}  // namespace

OperatorPlan plan_operator(const Scene& scene, const RobotModel& robot,
                           const OperatorOptions& options) {
  return Planner(scene, robot, options).run();
}

std::vector<hand::HandSample> operate(const Scene& scene, const RobotModel& robot,
                                      const OperatorOptions& options) {
  return plan_operator(scene, robot, options).trace;
}

}  // namespace vdt::experiment
