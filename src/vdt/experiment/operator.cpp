#include "vdt/experiment/operator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <random>

#include "vdt/core/units.hpp"
#include "vdt/robot/kinematics.hpp"
#include "vdt/sim/cell.hpp"
#include "vdt/sim/checks.hpp"
#include "vdt/sim/gripper.hpp"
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
                "vdt operator seed %llu (tracker %g mm %g deg, tremor %g mm, judgement %g mm, "
                "stopping short %g mm%s)",
                static_cast<unsigned long long>(o.seed), o.tracker_noise_mm, o.tracker_noise_deg,
                o.tremor_mm, o.judgement_mm, o.stop_short_mm,
                o.aim_past_contacts ? ", aims past contacts" : "");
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
enum Stream : uint64_t {
  kJudgementStream = 1,
  kTrackerStream = 2,
  kTremorStream = 3,
  kPerceptionStream = 4
};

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
    0.003;                             // lowest finger corner above the table at a grasp [m]
constexpr double kPlaceGap = 0.002;    // a part is let go this far above its support [m]
constexpr double kSlideLift = 0.005;   // a part pushed along the table is lifted this much [m]
constexpr double kPreContact = 0.015;  // the push towards faces starts this far from them [m]
constexpr double kInsertGrip = 0.010;  // a shaft is gripped this far below its top [m]
constexpr double kProbeDepth =
    0.005;  // lowering a shaft, its bottom aims this far into the hole [m]
constexpr double kSeenInDepth = 0.002;     // the display shows it this far below the mouth: in [m]
constexpr double kReachMargin = 0.005;     // poses must stay reachable this much further out [m]
constexpr double kGripMargin = 0.3;        // extra wait for the gripper [s]
constexpr double kGripHeightStep = 0.004;  // higher grips are tried in these steps [m]
constexpr int kGripHeightSteps = 10;       // at most this many steps up
constexpr double kMinGripOverlap = 0.005;  // the fingers cover at least this much of the part [m]
constexpr double kPathStep = 0.005;        // a path is checked for collisions this often [m]
constexpr int kGraspAttempts = 3;
constexpr double kPastJudgements = 2.0;  // trusting contacts, push past by 2 RMS judgements more //
                                         // grasps tried before going on regardless
constexpr double kLiftOff = 0.002;       // a lifted part is checked from this high up [m]
constexpr double kApproachStep = 0.010;  // approach heights above a placement, in steps [m]
// Via points beside the straight way round an obstacle, this far out [mm].
constexpr std::array<double, 5> kViaOffsetsMm{40, 60, 90, 120, 160};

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

// ---------------------------------------------------------------- the noise model

// Tracker noise and tremor added to each planned sample as it is emitted (so
// that the operator can watch the display while it plans). The draws are made
// in sample order, so the trace is the same whether it is built at once or
// sample by sample.
class Noise {
 public:
  explicit Noise(const OperatorOptions& o)
      : tracker_(splitmix64(o.seed ^ kTrackerStream)),
        amplitude_(mm_to_m(o.tremor_mm) * std::sqrt(2.0 / kComponents)),
        sigma_p_(mm_to_m(o.tracker_noise_mm)),
        sigma_r_(deg_to_rad(o.tracker_noise_deg)) {
    // Tremor: per axis a sum of kComponents sinusoids with frequencies uniform
    // in the band and uniform phases, scaled to the RMS asked for.
    Random tremor_random(splitmix64(o.seed ^ kTremorStream));
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < kComponents; ++k) {
        frequency_[a][k] =
            o.tremor_low_hz + (o.tremor_high_hz - o.tremor_low_hz) * tremor_random.uniform();
        phase_[a][k] = 2 * kPi * tremor_random.uniform();
      }
  }

  hand::HandSample noisy(const PlannedSample& s) {
    hand::HandSample h;
    h.t = s.t;
    Vector3d shake = Vector3d::Zero();
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < kComponents; ++k)
        shake[a] += amplitude_ * std::sin(2 * kPi * frequency_[a][k] * s.t + phase_[a][k]);
    Vector3d noise_p, noise_r;
    for (int a = 0; a < 3; ++a)
      noise_p[a] = sigma_p_ * tracker_.normal();
    for (int a = 0; a < 3; ++a)
      noise_r[a] = sigma_r_ * tracker_.normal();
    h.X_WP = s.X_WP;
    h.X_WP.translation() += shake + noise_p;
    if (noise_r.norm() > 0)
      h.X_WP.linear() = Eigen::AngleAxisd(noise_r.norm(), noise_r.normalized()).toRotationMatrix() *
                        s.X_WP.linear();
    h.flex_count = hand::kFingerCount;
    for (int f = 0; f < hand::kFingerCount; ++f)
      h.flex[f] = s.flex;
    h.grip_close = s.grip_close;
    h.grip_open = s.grip_open;
    return h;
  }

 private:
  static constexpr int kComponents = 8;
  Random tracker_;
  std::array<std::array<double, kComponents>, 3> frequency_{}, phase_{};
  double amplitude_, sigma_p_, sigma_r_;
};

// ---------------------------------------------------------------- the planner

class Planner {
 public:
  Planner(const Scene& scene, const RobotModel& robot, const OperatorOptions& options)
      : scene_(scene),
        robot_(robot),
        options_(options),
        judgement_(splitmix64(options.seed ^ kJudgementStream)),
        perception_(splitmix64(options.seed ^ kPerceptionStream)),
        noise_(options),
        cell_(robot, scene) {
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
    if (options.stop_short_mm < 0)
      bad("stop_short_mm", options.stop_short_mm, "must be >= 0");
    if (!(options.look_s > 0) || !(options.insert_time_limit_s > 0))
      bad("look_s", options.look_s, "and insert_time_limit_s must be positive");
    if (!(options.tremor_low_hz > 0 && options.tremor_high_hz >= options.tremor_low_hz))
      bad("tremor_low_hz", options.tremor_low_hz, "needs 0 < tremor_low_hz <= tremor_high_hz");
    if (!(options.grip_speed_mm_s >= 0))
      bad("grip_speed_mm_s", options.grip_speed_mm_s, "must be >= 0 (0: the robot's)");
    if (options_.grip_speed_mm_s == 0)
      options_.grip_speed_mm_s = m_to_mm(robot.finger_speed);
    for (const SceneObject& o : scene_.objects)
      believed_.push_back(o.X_WO);
    q_ = scene_.initial_joints;
    X_WT_ = tool_pose(robot_, q_);
    // The palm is put on the robot's hand, so the tool in the palm is known.
    const Isometry3d X_WP0 = X_WT_ * X_TH(robot_) * palm_in_flange();
    X_PT_ = X_WP0.inverse() * X_WT_;
    X_WP_ = X_WP0;
    const Vector3d finger = finger_size(robot_);
    finger_half_height_ = 0.5 * finger.z();
    finger_length_ = finger.x();
    finger_thickness_ = finger.y();
  }

  OperatorPlan run() {
    if (scene_.goals.empty())
      fail("goals", "the scene states no goal, so the operator has no task");
    const std::vector<const Goal*> order = goal_order();
    result_.task = task_name();
    begin();
    for (const Goal* g : order)
      switch (g->type) {
        case GoalType::OnTopOf:
          place_on(scene_.find(g->object), scene_.find(g->support));
          break;
        case GoalType::Touching:
          push_into(*g);
          break;
        case GoalType::Inside:
          insert(*g);
          break;
        case GoalType::At:
          place_at(*g);
          break;
      }
    finish();
    result_.X_PT = X_PT_;
    return std::move(result_);
  }

 private:
  // ------------------------------------------------------------ the order of the goals

  // The goals' one type ("on_top_of", "touching", "inside", "at"), or "cell" for a mix.
  std::string task_name() const {
    const GoalType type = scene_.goals.front().type;
    for (const Goal& g : scene_.goals)
      if (g.type != type)
        return "cell";
    return std::string(to_string(type));
  }

  // Where a goal puts its part, as the operator sees the scene before it
  // starts: the horizontal centre of the part there, the radius of its
  // footprint and the height of its bottom; nothing for "touching" (the part
  // ends against walls it is pushed to, covering nothing another part enters).
  struct Footprint {
    Eigen::Vector2d centre;
    double radius = 0;  // [m]
    double bottom = 0;  // [m]
  };
  std::optional<Footprint> footprint(const Goal& g) const {
    const SceneObject& o = scene_.objects[scene_.find(g.object)];
    const Eigen::AlignedBox3d b = o.bounds_O();
    const double radius =
        std::hypot(std::max(-b.min().x(), b.max().x()), std::max(-b.min().y(), b.max().y()));
    switch (g.type) {
      case GoalType::OnTopOf: {
        const int s = scene_.find(g.support);
        const Vector3d p = top_centre(scene_.objects[s], believed_[s]);
        return Footprint{p.head<2>(), radius, p.z()};
      }
      case GoalType::Inside: {
        const int h = scene_.find(g.hole);
        const Vector3d p = believed_[h] * scene_.objects[h].hole_floor_O();
        return Footprint{p.head<2>(), radius, p.z()};
      }
      case GoalType::At:
        return Footprint{g.X_WO.translation().head<2>(), radius, g.X_WO.translation().z()};
      case GoalType::Touching:
        return std::nullopt;
    }
    return std::nullopt;
  }

  // Whether goal `first` must be done before goal `then`: `then` needs an
  // object that `first` moves (its support, hole or walls) in its final
  // place, or `then` puts its part higher up where `first`'s part and the
  // fully opened fingers round it go (a part is not put down over, or
  // beside, a hole another part must still enter).
  bool must_precede(const Goal& first, const Goal& then) const {
    const auto named = [&](const std::string& n) { return !n.empty() && n == first.object; };
    if (named(then.support) || named(then.hole) ||
        std::any_of(then.with.begin(), then.with.end(), named))
      return true;
    const std::optional<Footprint> a = footprint(first), b = footprint(then);
    const double fingers = 0.5 * robot_.max_opening + finger_thickness_;
    return a && b && (a->centre - b->centre).norm() < a->radius + fingers + b->radius &&
           b->bottom > a->bottom + kPlaceGap;
  }

  // The goals in an order that keeps the later ones possible (must_precede),
  // otherwise in the scene's order.
  std::vector<const Goal*> goal_order() const {
    std::vector<const Goal*> pending, order;
    for (const Goal& g : scene_.goals)
      pending.push_back(&g);
    while (!pending.empty()) {
      auto ready = std::find_if(pending.begin(), pending.end(), [&](const Goal* g) {
        return std::none_of(pending.begin(), pending.end(),
                            [&](const Goal* h) { return h != g && must_precede(*h, *g); });
      });
      if (ready == pending.end())
        fail("goals", "the goals form a cycle: each needs another done first (\"" +
                          pending.front()->object + "\" among them)");
      order.push_back(*ready);
      pending.erase(ready);
    }
    return order;
  }

  // ------------------------------------------------------------ errors

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw InputError({scene_.source, 0, field}, what);
  }
  [[noreturn]] static void bad(const std::string& field, double value, const std::string& what) {
    throw InputError({"operator options", 0, field}, "value " + std::to_string(value) + " " + what);
  }
  static std::string mm_text(double length) {
    char b[32];
    std::snprintf(b, sizeof b, "%.1f mm", m_to_mm(length));
    return b;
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
    result_.trace.push_back(noise_.noisy(s));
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
    // The cell posed at q (sim::Cell::pose: the robot and the held part).
    place_believed();
    cell_.gripper = GripperState{};
    cell_.gripper.travel = {0.5 * opening, 0.5 * opening};
    cell_.gripper.held = held;
    cell_.gripper.X_TO = X_TO;
    cell_.pose(q);
    last_hit_ = cell_.rules.first_collision(cell_.world, held);
    return !last_hit_.has_value();
  }

  // The objects of the planner's cell where the operator believes them.
  void place_believed() {
    for (size_t i = 0; i < believed_.size(); ++i)
      cell_.world.set_pose(cell_.world.object_body(static_cast<int>(i)), believed_[i]);
  }

  // The name of what the last check that failed struck (not the robot).
  std::string last_obstacle() const {
    if (!last_hit_)
      return "";
    const CollisionWorld& world = cell_.world;
    const int b = last_hit_->a >= world.num_robot_bodies() ? last_hit_->a : last_hit_->b;
    return world.name(b);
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
    // What the fully opened fingers struck at the release with a grip tried
    // before this one (lower or steeper); empty when none was refused so.
    std::string opening_blocked_by;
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

  // Grasps of object i (judgement offset e), the lowest grip first and at each
  // height the steepest pitch first; the caller checks the placement with
  // `place_ok`. Higher grips are tried when a low one cannot be placed (the
  // open fingers would hit a container's walls): the grip height comes from
  // the finger length and the free space around the part.
  template <typename PlaceOk>
  Grasp choose_grasp(int i, const Vector3d& e, double grip_height_override, PlaceOk&& place_ok) {
    const SceneObject& o = scene_.objects[i];
    if (!o.movable)
      fail("goals", "object \"" + o.name + "\" is not movable");
    if (!upright(believed_[i]))
      fail("goals", "object \"" + o.name + "\" does not stand upright");
    opening_blocker_.clear();
    for (int step = 0; step <= kGripHeightSteps; ++step)
      for (int pitch_deg = -90; pitch_deg <= -45; pitch_deg += 5) {
        const double pitch = deg_to_rad(pitch_deg);
        double g = std::max(kFingerTipClearance + finger_drop(pitch),
                            o.height() - (finger_length_ - 0.005)) +
                   step * kGripHeightStep;
        if (grip_height_override > 0)
          g = std::max(g, grip_height_override);
        if (step > 0 && (grip_height_override > 0 || g > o.height() - kMinGripOverlap))
          continue;
        const Vector3d p_grasp = believed_[i].translation() + e + Vector3d(0, 0, g);
        for (const auto& [roll, width] : grip_rolls(i, p_grasp, pitch)) {
          std::optional<Grasp> c = grasp_at(i, p_grasp, pitch, roll, width, g);
          if (c && place_ok(*c)) {
            c->opening_blocked_by = opening_blocker_;
            return *c;
          }
        }
      }
    if (!opening_blocker_.empty())
      fail("goals", "at no grip height (up to " + mm_text(o.height() - kMinGripOverlap) +
                        " above its bottom) and pitch can \"" + o.name +
                        "\" be let go at its goal: the RV-M1's hand opens only fully, on GO (" +
                        mm_text(robot_.max_opening) + "; it has no part-way opening), and the " +
                        "open fingers would strike \"" + opening_blocker_ + "\"");
    fail("goals", "no pitch between -90 and -45 deg reaches object \"" + o.name + "\" at " +
                      mm(believed_[i].translation()) + " and its goal free of collisions");
  }

  // A grasp of object i with the TCP at p_grasp, or nothing when the part is
  // too wide or the open gripper cannot come down to it from above freely.
  std::optional<Grasp> grasp_at(int i, const Vector3d& p_grasp, double pitch, double roll,
                                double width, double g) {
    if (width > robot_.max_opening - 0.004)
      return std::nullopt;
    const auto at = tool_at(p_grasp, pitch, roll);
    const Vector3d p_above(p_grasp.x(), p_grasp.y(),
                           highest_top(-1) + kClearance + finger_drop(pitch));
    const auto above = tool_at(p_above, pitch, roll);
    if (!at || !above)
      return std::nullopt;
    // The open gripper comes down free of everything (checked at a few heights).
    for (int k = 0; k <= 4; ++k) {
      const Vector3d p = p_grasp + (p_above - p_grasp) * (k / 4.0);
      const auto t = tool_at(p, pitch, roll);
      if (!t || !free_at(t->q, robot_.max_opening, -1, Isometry3d::Identity()))
        return std::nullopt;
    }
    Grasp c;
    c.pitch = pitch;
    c.roll = roll;
    c.width = width;
    c.grip_height = g;
    c.at = *at;
    c.above = *above;
    c.X_TO = at->X_WT.inverse() * believed_[i];
    return c;
  }

  // ------------------------------------------------------------ paths

  // Whether the tool can move straight from a to b (pitch, roll, gripper
  // `opening`, holding `held` at X_TO) free of the objects, checked every
  // kPathStep with the same collision rules as teaching and verification.
  bool segment_free(const Vector3d& a, const Vector3d& b, double pitch, double roll, double opening,
                    int held, const Isometry3d& X_TO) {
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / kPathStep)));
    for (int k = 0; k <= n; ++k) {
      const auto t = tool_at(a + (b - a) * (static_cast<double>(k) / n), pitch, roll);
      if (!t || !free_at(t->q, opening, held, X_TO))
        return false;
    }
    return true;
  }

  bool path_free(const std::vector<Vector3d>& path, double pitch, double roll, double opening,
                 int held, const Isometry3d& X_TO) {
    for (size_t k = 1; k < path.size(); ++k)
      if (!segment_free(path[k - 1], path[k], pitch, roll, opening, held, X_TO))
        return false;
    return true;
  }

  static double path_length(const std::vector<Vector3d>& path) {
    double l = 0;
    for (size_t k = 1; k < path.size(); ++k)
      l += (path[k] - path[k - 1]).norm();
    return l;
  }

  // The shortest free way for the held part from the tool at `from` to the
  // tool at `to`: up to the higher of the two, then straight or through one
  // via point beside the straight line, or over everything (up to z_over,
  // across, down). Empty when none is free.
  std::vector<Vector3d> carry_route(const Vector3d& from, const Vector3d& to, double z_over,
                                    double pitch, double roll, double width) {
    const double z = std::max(from.z(), to.z());
    const Vector3d up(from.x(), from.y(), z), across(to.x(), to.y(), z);
    // The check starts once the part is off what it stood on.
    const Vector3d start = from + Vector3d(0, 0, kLiftOff);
    std::vector<std::vector<Vector3d>> routes{{start, up, across, to}};
    Vector3d side = (across - up).cross(Vector3d::UnitZ());
    if (side.norm() > 1e-9)
      side.normalize();
    for (double d_mm : kViaOffsetsMm)
      for (double sign : {1.0, -1.0})
        routes.push_back(
            {start, up, 0.5 * (up + across) + sign * mm_to_m(d_mm) * side, across, to});
    routes.push_back(
        {start, Vector3d(from.x(), from.y(), z_over), Vector3d(to.x(), to.y(), z_over), to});
    std::stable_sort(routes.begin(), routes.end(),
                     [](const auto& a, const auto& b) { return path_length(a) < path_length(b); });
    for (const auto& r : routes)
      if (path_free(r, pitch, roll, width, held_, X_TO_))
        return r;
    return {};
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
  // Chooses a grasp of part i (first aimed off by e) and picks it up. The
  // operator sees a grasp that does not hold (on the display the part stays
  // behind): it opens, lifts and tries again with a new judgement, at most
  // kGraspAttempts times. Whether the fingers hold it is found with the
  // gripper's rules of the shared simulation (sim/gripper.hpp).
  template <typename PlaceOk>
  Grasp take(int i, Vector3d e, double grip_height_override, PlaceOk&& place_ok) {
    for (int attempt = 1;; ++attempt) {
      const Grasp c = choose_grasp(i, e, grip_height_override, place_ok);
      if (attempt >= kGraspAttempts || grasp_holds(i, c)) {
        pick(i, c);
        return c;
      }
      missed_pick(c);
      e = judge();
    }
  }

  bool grasp_holds(int i, const Grasp& c) {
    // GC on the planner's cell, open fingers at the grasp's joints.
    place_believed();
    cell_.gripper = GripperState{};
    cell_.gripper.travel = {0.5 * robot_.max_opening, 0.5 * robot_.max_opening};
    cell_.pose(c.at.q);
    return cell_.close() == i;
  }

  // A grasp that did not hold: down, close, wait, open, wait, up.
  void missed_pick(const Grasp& c) {
    transit(c.above.X_WT.translation(), c.above.X_WT.translation().z(), c.pitch, c.roll);
    go_exact(c.at, kPreciseWidth);
    const double wait = robot_.max_opening / mm_to_m(options_.grip_speed_mm_s) + kGripMargin;
    press(true);
    hold(wait);
    press(false);
    hold(wait);
    go_exact(c.above, kTransportWidth);
  }

  void pick(int i, const Grasp& c) {
    transit(c.above.X_WT.translation(), c.above.X_WT.translation().z(), c.pitch, c.roll);
    go_exact(c.at, kPreciseWidth);
    press(true);
    hold((robot_.max_opening - c.width) / mm_to_m(options_.grip_speed_mm_s) + kGripMargin);
    held_ = i;
    X_TO_ = c.X_TO;
    result_.pitches.push_back(c.pitch);
    result_.grip_heights.push_back(c.grip_height);
    result_.opening_blocked_by.push_back(c.opening_blocked_by);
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

  // Puts part i on `support` (a plate, a cube, or a container's floor): comes
  // down from above onto the place, lets go, and lifts away; every step, the
  // open fingers at the release included, checked free of the objects.
  void place_on(int i, int support) {
    const SceneObject& s = scene_.objects[support];
    if (!upright(believed_[support]))
      fail("goals", "support \"" + s.name + "\" does not stand upright");
    // Where the part goes: its bottom on the support's top (as the operator
    // sees them), off by the judgement; any yaw.
    place_part(i, top_centre(s, believed_[support]), std::nullopt, "\"" + s.name + "\"");
  }

  // "at": the part's bottom centre at the goal's position, turned to its
  // yaw (modulo the part's symmetry), standing upright.
  void place_at(const Goal& goal) {
    const int i = scene_.find(goal.object);
    if (goal.X_WO.linear().col(2).z() < 1.0 - 1e-9)
      fail("goals", "the operator sets \"" + goal.object + "\" down upright only, not tilted");
    const double period = scene_.objects[i].yaw_symmetry();
    const std::optional<double> yaw =
        period > 0 ? std::optional<double>(yaw_of(goal.X_WO.linear().col(0))) : std::nullopt;
    place_part(i, goal.X_WO.translation(), yaw, mm(goal.X_WO.translation()));
  }

  // Puts part i with its bottom centre at p_goal (off by the judgement),
  // turned to `yaw` modulo its symmetry when given: chooses a grasp from
  // which the placement, the approach from above and the release with the
  // fully opened fingers are free, carries the part there by the shortest
  // free route, lets it go kPlaceGap above and lifts away.
  void place_part(int i, const Vector3d& p_goal, std::optional<double> yaw,
                  const std::string& where) {
    const Vector3d e_grasp = judge();
    const Vector3d e_place = judge();
    const Vector3d p_target = p_goal + e_place;
    const Vector3d p_release = p_target + Vector3d(0, 0, kPlaceGap);
    const double period = scene_.objects[i].yaw_symmetry();
    std::optional<ToolTarget> place, place_above;
    double roll = 0;
    const Grasp c = take(i, e_grasp, -1, [&](const Grasp& g) {
      // The roll at the goal: the grasp's, or the one turning the part to the yaw.
      const std::optional<double> r = yaw ? roll_for_yaw(p_release, g, *yaw, period) : g.roll;
      if (!r)
        return false;
      Grasp turned = g;
      turned.roll = roll = *r;
      place = tool_for_object(p_release, g.pitch, roll, g.X_TO);
      if (!place || !free_at(place->q, g.width, i, g.X_TO))
        return false;
      place_above = approach_from_above(*place, turned, i);
      if (!place_above)
        return false;
      if (release_free(i, turned, *place, *place_above, p_target))
        return true;
      opening_blocker_ = last_obstacle();
      return false;
    });
    const double z_over = highest_top(i) + kClearance +
                          (c.at.X_WT.translation().z() - believed_[i].translation().z());
    const std::vector<Vector3d> route =
        carry_route(c.at.X_WT.translation(), place_above->X_WT.translation(),
                    std::max(z_over, place_above->X_WT.translation().z()), c.pitch, roll, c.width);
    if (route.empty())
      fail("goals", "no free way for \"" + scene_.objects[i].name + "\" to " + where);
    for (size_t k = 1; k + 1 < route.size(); ++k)
      go(route[k], c.pitch, roll, kTransportWidth);
    go_exact(*place_above, kTransportWidth);
    go_exact(*place, kPreciseWidth);
    Isometry3d X_WO = place->X_WT * c.X_TO;
    X_WO.translation().z() = p_target.z();
    release(X_WO, c.width);
    go_exact(*place_above, kTransportWidth);
  }

  // The lowest pose above `place` from which the held part comes straight
  // down to it free of everything (a container is entered from above).
  std::optional<ToolTarget> approach_from_above(const ToolTarget& place, const Grasp& g, int i) {
    const Vector3d p = place.X_WT.translation();
    const double z_max = highest_top(i) + kClearance + g.grip_height;
    for (double z = p.z() + kClearance; z <= z_max + kApproachStep; z += kApproachStep) {
      const Vector3d up(p.x(), p.y(), std::min(z, z_max));
      const auto t = tool_at(up, g.pitch, g.roll);
      if (t && segment_free(up, p, g.pitch, g.roll, g.width, i, g.X_TO))
        return t;
    }
    return std::nullopt;
  }

  // Whether the gripper, opened fully at the release (the hand opens fully on
  // GO, sim/gripper.hpp), and lifted back up is free of everything with the
  // part standing at p_target.
  bool release_free(int i, const Grasp& g, const ToolTarget& place, const ToolTarget& above,
                    const Vector3d& p_target) {
    const Isometry3d saved = believed_[i];
    believed_[i] = place.X_WT * g.X_TO;
    believed_[i].translation().z() = p_target.z();
    const bool ok = segment_free(place.X_WT.translation(), above.X_WT.translation(), g.pitch,
                                 g.roll, robot_.max_opening, -1, Isometry3d::Identity());
    believed_[i] = saved;
    return ok;
  }

  // Where part i (turned to R_WO_target, lifted kSlideLift) touches every
  // face the goal names; `normals` receives their outward normals.
  Vector3d contact_position(const Goal& goal, int i, const Matrix3d& R_WO_target,
                            std::vector<Vector3d>& normals) const {
    const SceneObject& o = scene_.objects[i];
    Vector3d p = believed_[i].translation();
    p.z() += kSlideLift;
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
    return p;
  }

  // The roll that turns the part held by g at p_WO to yaw_target (mod
  // `period`), by a few Newton steps on the yaw; nothing when out of reach.
  std::optional<double> roll_for_yaw(const Vector3d& p_WO, const Grasp& g, double yaw_target,
                                     double period) const {
    double roll = g.roll;
    for (int k = 0; k < 4; ++k) {
      const auto t = tool_for_object(p_WO, g.pitch, roll, g.X_TO);
      if (!t)
        return std::nullopt;
      const double yaw = yaw_of((t->X_WT * g.X_TO).linear().col(0));
      const auto t2 = tool_for_object(p_WO, g.pitch, roll + 0.01, g.X_TO);
      if (!t2)
        return std::nullopt;
      const double rate = wrap_angle(yaw_of((t2->X_WT * g.X_TO).linear().col(0)) - yaw) / 0.01;
      roll = wrap_angle(roll + wrap_period(yaw_target - yaw, period) / rate);
    }
    return roll;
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
    std::vector<Vector3d> normals;  // outward normals of the faces touched
    const Vector3d p = contact_position(goal, i, R_WO_target, normals);
    Vector3d away = Vector3d::Zero();
    for (const Vector3d& n : normals)
      away += n;
    Vector3d p_pre = p + kPreContact * away;
    // The aim: the contact position by eye, stopping short by the bias along
    // each face's normal; or, trusting the contacts, pushing on past the
    // faces by more than it could misjudge them (no stopping short: the
    // contact stops the part, and the operator sees it stop).
    Vector3d p_aim = p + judge();
    if (options_.aim_past_contacts)
      p_aim -= mm_to_m(options_.aim_past_mm + kPastJudgements * options_.judgement_mm) * away;
    else
      p_aim += mm_to_m(options_.stop_short_mm) * away;

    std::optional<ToolTarget> pre, aim, pre_above;
    double roll_target = 0;
    const Grasp c = take(i, e_grasp, -1, [&](const Grasp& g) {
      // The roll at the goal that turns the part to yaw_target.
      const std::optional<double> roll = roll_for_yaw(p_pre, g, yaw_target, period);
      if (!roll)
        return false;
      roll_target = *roll;
      pre = tool_for_object(p_pre, g.pitch, *roll, g.X_TO);
      aim = tool_for_object(p_aim, g.pitch, *roll, g.X_TO);
      if (!pre || !aim)
        return false;
      const Vector3d up(pre->X_WT.translation().x(), pre->X_WT.translation().y(),
                        highest_top(i) + kClearance + g.grip_height);
      pre_above = tool_at(up, g.pitch, *roll);
      return pre_above && free_at(pre->q, g.width, i, g.X_TO) &&
             free_at(pre_above->q, g.width, i, g.X_TO);
    });
    transit(pre_above->X_WT.translation(), transit_z(c.pitch), c.pitch, roll_target);
    go_exact(*pre, kTransportWidth);
    const size_t push_start = result_.trace.size();
    go_exact(*aim, kPreciseWidth);
    result_.adjust_samples.push_back(static_cast<int>((push_start + result_.trace.size()) / 2));
    hold(0.3);
    // Set the part down before letting go, as a person would: 1 mm above the
    // table by eye; trusting the contacts, down past the table until it stops
    // the part, so that it is let go resting on the table.
    const double down_by = options_.aim_past_contacts ? kSlideLift + mm_to_m(options_.aim_past_mm)
                                                      : kSlideLift - 0.001;
    if (const auto down =
            tool_for_object(p_aim - Vector3d(0, 0, down_by), c.pitch, roll_target, c.X_TO))
      go_exact(*down, kPreciseWidth);
    Isometry3d X_WO = aim->X_WT * c.X_TO;
    X_WO.translation() = p + Vector3d(0, 0, -kSlideLift);
    release(X_WO, c.width);
    transit(aim->X_WT.translation(), transit_z(c.pitch), c.pitch, roll_target);
  }

  // "inside": carry the shaft over the hole, aim by eye, then lower it and
  // look: in, or lift it, look at where it is beside the hole and correct,
  // until it goes in or the time is up. The operator does not know the
  // auxiliary lines' capture rule; it sees what the display shows.
  void insert(const Goal& goal) {
    const int i = scene_.find(goal.object);
    const int h = scene_.find(goal.hole);
    check_insertable(i, h);
    const SceneObject& block = scene_.objects[h];
    const Vector3d mouth = believed_[h] * block.hole_mouth_O();
    const Vector3d e_grasp = judge();
    Vector3d aim = judge();
    std::optional<InsertPoses> poses;
    const Grasp c = take(i, e_grasp, scene_.objects[i].height() - kInsertGrip, [&](const Grasp& g) {
      return std::abs(g.pitch + kPi / 2) < 1e-9 &&
             (poses = insert_poses(g, i, mouth + aim)).has_value();
    });
    transit(poses->over.X_WT.translation(),
            std::max(transit_z(c.pitch), poses->over.X_WT.translation().z()), c.pitch, c.roll);
    go_exact(poses->over, kPreciseWidth);
    const double t_start = now();
    bool in = false;
    while (!in && now() - t_start < options_.insert_time_limit_s) {
      // Lower the shaft into the mouth and look whether it went in.
      ++result_.insert_attempts;
      go_exact(poses->probe, kPreciseWidth);
      hold(options_.look_s);
      in = look().object_pose(i).translation().z() < mouth.z() - kSeenInDepth;
      if (in)
        break;
      // Not in: lift it, look where it is beside the hole, correct the aim.
      go_exact(poses->over, kPreciseWidth);
      hold(options_.look_s);
      aim -= seen_offset(i, mouth);
      const auto next = insert_poses(c, i, mouth + aim);
      if (!next)
        break;  // a correction out of reach: the operator gives up
      poses = next;
      go_exact(poses->over, kPreciseWidth);
    }
    result_.insert_seen_in = in;
    const ToolTarget& end = in ? poses->down : poses->probe;
    if (in)
      go_exact(end, kPreciseWidth);
    result_.insert_time_s = now() - t_start;
    // Where the operator believes the shaft goes: the hole's bottom, or
    // resting on the block where it gave up.
    Isometry3d X_WO = end.X_WT * c.X_TO;
    X_WO.translation().z() =
        in ? believed_[h].translation().z() + block.height() - block.hole_depth : mouth.z();
    release(X_WO, c.width);
    transit(end.X_WT.translation(), transit_z(c.pitch), c.pitch, c.roll);
  }

  void check_insertable(int i, int h) const {
    const SceneObject& o = scene_.objects[i];
    const SceneObject& block = scene_.objects[h];
    if (o.shape != ObjectShape::Cylinder)
      fail("goals[0].object", "the operator inserts cylinders only");
    if (!upright(believed_[h]))
      fail("goals[0].hole", "the hole must point straight up");
    if (2 * o.radius >= 2 * block.hole_radius)
      fail("goals[0].object",
           "\"" + o.name + "\" is wider than the hole of \"" + block.name + "\"");
  }

  // Tool poses of an insertion aimed at p_aim (the shaft's bottom centre on
  // the mouth): over (bottom kClearance above), probe (kProbeDepth into the
  // mouth) and down (fingertips kFingerTipClearance above the block).
  struct InsertPoses {
    ToolTarget over, probe, down;
  };
  std::optional<InsertPoses> insert_poses(const Grasp& g, int i, const Vector3d& p_aim) {
    const auto over = tool_for_object(p_aim + Vector3d(0, 0, kClearance), g.pitch, g.roll, g.X_TO);
    const auto probe =
        tool_for_object(p_aim - Vector3d(0, 0, kProbeDepth), g.pitch, g.roll, g.X_TO);
    const auto down = tool_for_object(p_aim + Vector3d(0, 0, kFingerTipClearance - g.grip_height),
                                      g.pitch, g.roll, g.X_TO);
    if (!over || !probe || !down || !free_at(over->q, g.width, i, g.X_TO))
      return std::nullopt;
    return InsertPoses{*over, *probe, *down};
  }

  // ------------------------------------------------------------ the display

  double now() const { return static_cast<double>(sample_index_) / options_.rate_hz; }

  // The teaching session fed the trace so far: what the display shows.
  const TeachSession& look() {
    if (!display_)
      display_ = std::make_unique<TeachSession>(robot_, scene_, options_.display);
    for (; fed_ < result_.trace.size(); ++fed_)
      display_->step(result_.trace[fed_]);
    return *display_;
  }

  // The horizontal offset of object i's axis from p_WH (the hole's mouth) as
  // the operator sees it on the display: the true offset plus an error of
  // visual judgement (RMS judgement_mm in the plane).
  Vector3d seen_offset(int i, const Vector3d& p_WH) {
    Vector3d d = look().object_pose(i).translation() - p_WH;
    d.z() = 0;
    const double sigma = mm_to_m(options_.judgement_mm) / std::sqrt(2.0);
    return d + Vector3d(sigma * perception_.normal(), sigma * perception_.normal(), 0);
  }

  const Scene& scene_;
  const RobotModel& robot_;
  OperatorOptions options_;
  Random judgement_;
  Random perception_;  // what the operator sees on the display, per look
  Noise noise_;
  // The cell the plan is tried in: the objects where the operator believes
  // them, the robot posed at the configuration tried (free_at, grasp_holds).
  Cell cell_;
  std::optional<ContactPair> last_hit_;  // what the last free_at found, if anything
  std::string opening_blocker_;          // what the open fingers struck at a refused release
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
  double finger_thickness_ = 0.008;  // across the closing direction's faces [m]
  long sample_index_ = 0;
  OperatorPlan result_;
  std::unique_ptr<TeachSession> display_;  // what the operator watches (created when needed)
  size_t fed_ = 0;                         // trace samples the display has been fed
};

}  // namespace

OperatorPlan plan_operator(const Scene& scene, const RobotModel& robot,
                           const OperatorOptions& options) {
  return Planner(scene, robot, options).run();
}

PlanOutcome try_plan_operator(const Scene& scene, const RobotModel& robot,
                              const OperatorOptions& options) {
  // The options are checked outside: a bad option is the caller's error.
  Planner planner(scene, robot, options);
  // What the planner refuses is this trial's outcome. The planner reports it
  // by InputError from deep inside its search; this is the one place that
  // turns it into a returned value.
  try {
    return {planner.run(), ""};
  } catch (const InputError& e) {
    return {std::nullopt, e.what()};
  }
}

std::vector<hand::HandSample> operate(const Scene& scene, const RobotModel& robot,
                                      const OperatorOptions& options) {
  return plan_operator(scene, robot, options).trace;
}

}  // namespace vdt::experiment
