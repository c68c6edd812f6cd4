#include "vdt/viz/program_state.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "vdt/core/error.hpp"
#include "vdt/core/units.hpp"
#include "vdt/program/timing.hpp"
#include "vdt/sim/cell.hpp"

namespace vdt::viz {

namespace {
// Times this close outside the program's range are at its ends [s].
constexpr double kTimeSlack = 1e-9;
}  // namespace

namespace {

// The waypoints' held names must name scene objects.
void check_held_names(const Program& program, const Scene& scene) {
  for (size_t k = 0; k < program.waypoints.size(); ++k) {
    const std::string& held = program.waypoints[k].held;
    if (!held.empty() && scene.find(held) < 0)
      throw InputError({"", 0, "waypoints[" + std::to_string(k) + "].held"},
                       "object \"" + held + "\" is not in the scene " + scene.source);
  }
}

// Where a straight segment stops when the arm cannot follow its line: the
// last of verification's steps (sim/motion.hpp) that it reaches.
struct SegmentStop {
  int segment = -1;    // the segment's first waypoint; -1 none computed
  double s = 2;        // the fraction of the first step it cannot reach (> 1: none)
  Joints q{};          // the configuration it stops at
  std::string reason;  // verification's unreachable problem
};

SegmentStop find_stop(const RobotModel& robot, const Waypoint& a, const Waypoint& b, int segment) {
  SegmentStop stop;
  stop.segment = segment;
  stop.q = a.q;
  double last_s = 0;
  const auto failure =
      for_each_motion_step(robot, a.q, b.q, b.motion, MotionOptions{}, [&](const Joints& q, double s) {
        stop.q = q;
        last_s = s;
        return true;
      });
  if (failure) {
    stop.s = last_s;
    stop.reason = "straight line leaves the reach: " + failure->message(robot);
  }
  return stop;
}

}  // namespace

/// The cell replayed through waypoint `through` and its events.
struct ProgramStepper::Replayed {
  Replayed(const RobotModel& robot, const Program& program, const Scene& scene)
      : cell(robot, scene), events(index_events(program)) {}
  Cell cell;
  EventsByWaypoint events;
  int through = -1;
  SegmentStop stop;  // of the last straight segment asked for
};

ProgramStepper::ProgramStepper(const RobotModel& robot, const Program& program, const Scene& scene)
    : robot_(robot), program_(program), scene_(scene) {
  if (program.waypoints.empty())
    throw InputError({"", 0, "--time"}, "the program has no waypoints");
  check_held_names(program, scene);
}

ProgramStepper::~ProgramStepper() = default;

const Cell* ProgramStepper::cell() const {
  return replayed_ ? &replayed_->cell : nullptr;
}

ProgramInstant ProgramStepper::at(double t, std::vector<Isometry3d>& X_WO) {
  const std::vector<Waypoint>& w = program_.waypoints;
  const double t_first = w.front().t, t_last = w.back().t;
  if (!std::isfinite(t) || t < t_first - kTimeSlack || t > t_last + kTimeSlack) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%g s lies outside the program's time range [%g, %g] s", t,
                  t_first, t_last);
    throw InputError({"", 0, "--time"}, buf);
  }
  // The segment [w[i].t, w[i + 1].t] holding t (the last waypoint at its time).
  const auto after = std::upper_bound(w.begin(), w.end(), t,
                                      [](double time, const Waypoint& p) { return time < p.t; });
  const int i = std::max(0, static_cast<int>(after - w.begin()) - 1);
  const int j = std::min(i + 1, static_cast<int>(w.size()) - 1);

  // The cell replayed through waypoint i and its gripper events (sim/cell.hpp);
  // from where it was when i lies ahead, from the start when behind.
  if (!replayed_ || replayed_->through > i)
    replayed_ = std::make_unique<Replayed>(robot_, program_, scene_);
  Cell& cell = replayed_->cell;
  const auto ignore = [](const GripperEvent&, auto&&) {};
  for (int k = replayed_->through + 1; k <= i; ++k) {
    cell.pose(w[k].q);
    const auto [first, last] = replayed_->events.equal_range(k);
    cell.run_events(first, last, GripperOptions{}, ignore, ignore);
  }
  replayed_->through = i;
  // Then along the motion to w[j], in time.
  ProgramInstant out;
  out.segment = i;
  const double span = w[j].t - w[i].t;
  const double s = span > 0 ? std::clamp((t - w[i].t) / span, 0.0, 1.0) : 0.0;
  // The one motion rule (program/segment.hpp); a straight segment the arm
  // cannot follow stops where verification's replay stops.
  if (w[j].motion == Motion::Straight && j != i && replayed_->stop.segment != i)
    replayed_->stop = find_stop(robot_, w[i], w[j], i);
  const IkResult ik = MotionSegment(robot_, w[i].q, w[j].q, w[j].motion).at(s);
  out.q = ik.q;
  if (w[j].motion == Motion::Straight && j != i && (s > replayed_->stop.s || !ik.ok())) {
    out.q = replayed_->stop.q;
    out.stopped = replayed_->stop.reason;
  }
  cell.pose(out.q);
  out.finger_travel = cell.gripper.travel;
  out.held = cell.gripper.held;
  X_WO.resize(scene_.objects.size());
  for (size_t k = 0; k < scene_.objects.size(); ++k)
    X_WO[k] = cell.object_pose(static_cast<int>(k));
  return out;
}

ProgramInstant program_state_at(const RobotModel& robot, const Program& program, const Scene& scene,
                                double t, std::vector<Isometry3d>& X_WO) {
  ProgramStepper stepper(robot, program, scene);
  return stepper.at(t, X_WO);
}

UnitClock::UnitClock(const Program& program, int speed, double grip_dwell) : speed_(speed) {
  // Each waypoint's arrival and departure, as unit_program_duration adds them up.
  const auto& w = program.waypoints;
  double u = 0;
  for (size_t i = 0; i < w.size(); ++i) {
    if (i > 0)
      u += unit_segment_time(w[i - 1], w[i], speed, program_top_speed(program));
    t_.push_back(w[i].t);
    arrive_.push_back(u);
    for (const GripperEvent& e : program.events)
      if (e.waypoint == static_cast<int>(i))
        u += unit_event_time(e, grip_dwell, program_open_time(program));
    leave_.push_back(u);
  }
}

double UnitClock::unit_time(double t) const {
  if (t_.empty() || t <= t_.front())
    return 0.0;
  if (t >= t_.back())
    return arrive_.back();
  // At waypoint i (its arrival), or in the move from it (after its events) to i + 1.
  const size_t i = static_cast<size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
  if (t == t_[i])
    return arrive_[i];
  const double span = t_[i + 1] - t_[i];
  const double s = span > 0 ? (t - t_[i]) / span : 1.0;
  return leave_[i] + s * (arrive_[i + 1] - leave_[i]);
}

double UnitClock::program_time(double u) const {
  if (t_.empty())
    return 0.0;
  if (u <= 0)
    return t_.front();
  if (u >= end())
    return t_.back();
  // At a waypoint while its events run; else in the move into the next one.
  const size_t i =
      static_cast<size_t>(std::upper_bound(arrive_.begin(), arrive_.end(), u) - arrive_.begin());
  if (u <= leave_[i - 1])
    return t_[i - 1];
  const double span = arrive_[i] - leave_[i - 1];
  const double s = span > 0 ? (u - leave_[i - 1]) / span : 1.0;
  return t_[i - 1] + s * (t_[i] - t_[i - 1]);
}

hand::HandPose hand_on_robot(const RobotModel& robot, const RobotFrames& frames, double flex,
                             const hand::HandModel& model) {
  // The palm (its face is -z of P) against the hand's -z face, turned about
  // the approach axis so that it faces the hand, its centre 10 mm behind the
  // flange (towards the wrist): the fingers curl around the hand's lower edge.
  const hand::RigidPartSpec& palm = model.spec().rigid[hand::kPalmPart];
  double bottom_z = -0.018;
  const Component& hand_component = robot.components[robot.hand_index];
  if (robot.closed_form() && !hand_component.geometry.empty()) {
    const Geometry& g = hand_component.geometry.front();
    bottom_z = g.X_LG.translation().z() - g.half_extents().z();
  }
  const double palm_z = bottom_z - palm.half_extents.z() + palm.p_PG.z();
  const Isometry3d X_FP = make_pose(Vector3d(-0.01, 0, palm_z), rot_x(kPi));
  const std::array<double, 5> bend{flex, flex, flex, flex, flex};
  return hand::pose_hand(model, frames.X_WT * X_TH(robot) * X_FP, bend);
}

}  // namespace vdt::viz
