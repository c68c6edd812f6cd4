#include "vdt/teach/session.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "vdt/core/units.hpp"

namespace vdt {

namespace {

// Interpolated tool pose between two poses at s in [0, 1], back in the arm's reach.
Isometry3d interpolate_pose(const Isometry3d& a, const Vector3d& p_b, const Matrix3d& R_b, double s,
                            double j1) {
  Isometry3d X = Isometry3d::Identity();
  X.translation() = a.translation() + s * (p_b - a.translation());
  X.linear() = Quaterniond(a.linear()).slerp(s, Quaterniond(R_b)).toRotationMatrix();
  return project_to_5dof(X, j1);
}

RejectReason reason_of(const IkResult& r) {
  return r.failure == IkFailure::JointLimit ? RejectReason::JointLimit : RejectReason::OutOfReach;
}

// The one table of reject reasons and their names.
constexpr std::array<std::pair<RejectReason, std::string_view>, 5> kRejectReasons{{
    {RejectReason::None, "none"},
    {RejectReason::OutOfReach, "out_of_reach"},
    {RejectReason::JointLimit, "joint_limit"},
    {RejectReason::Contact, "contact"},
    {RejectReason::GripperBlocked, "gripper_blocked"},
}};

// Teaching refuses a replayed step whose overlap passes this share of
// verification's tolerance, so that a program rounded in its file still passes.
constexpr double kMotionToleranceShare = 0.5;
// Most slide iterations pushing a slid pose out of what it penetrates.
constexpr int kMaxSlideIterations = 16;
// Checks of the way from the contact to the slid pose.
constexpr int kSlidePathChecks = 4;
// A contact leaves the robot where it was (a rest, with the hand still) when
// the tool moves less than this [m]: verification's penetration tolerance,
// below anything the eye or the drive unit's 0.1 mm resolution shows.
constexpr double kRestTravel = kPenetrationTolerance;

}  // namespace

std::string_view to_string(RejectReason reason) {
  for (const auto& [r, name] : kRejectReasons)
    if (r == reason)
      return name;
  return "none";
}

TeachSession::TeachSession(RobotModel robot, Scene scene, TeachOptions options)
    : robot_(std::move(robot)),
      scene_(std::move(scene)),
      options_(options),
      gesture_(options.gesture),
      filter_(options.filter_params),
      cell_(robot_, scene_),
      probe_(cell_) {
  check_scene_start(robot_, scene_);
  if (!(options_.grip_speed > 0))
    options_.grip_speed = robot_.finger_speed;
  aux_ = AuxLineConstraint(scene_, options_.aux);
  object_poses_.resize(scene_.objects.size());
  state_.shown_travel = cell_.gripper.travel;
  apply(scene_.initial_joints);
  state_.hand = hand::pose_hand(hand_model_, hand::HandSample{});
  // The program's header.
  set_program_robot(program_, robot_);
  program_.scene = scene_.json;
}

void TeachSession::apply(const Joints& q) {
  // The cell takes q (the robot and its held part, sim::Cell::pose); the
  // viewers' copy and the probe follow it.
  cell_.pose(q);
  state_.q = cell_.q;
  state_.gripper = cell_.gripper;
  probe_.copy_state_from(cell_);
}

bool TeachSession::configuration_free(const Joints& q) {
  probe_.pose(q);
  const std::optional<ContactPair> hit = probe_.rules.first_collision(probe_.world, probe_.gripper.held);
  if (hit)
    last_pair_ = *hit;
  return !hit.has_value();
}

bool TeachSession::motion_free(const Joints& q_to) {
  // The motion as verification replays it (sim/motion.hpp). With contacts on,
  // both ends are checked strictly already; the steps between them may not
  // overlap more than a share of verification's tolerance. With contacts off,
  // every step's collisions become problems.
  const Joints q_from = state_.q;
  const double tolerance = kMotionToleranceShare * options_.penetration_tolerance;
  const int next_waypoint = static_cast<int>(program_.waypoints.size());
  const int held = cell_.gripper.held;
  bool free = true;
  const auto visit = [&](const Joints& q, double s) {
    if (options_.contacts && s >= 1.0)
      return true;
    probe_.pose(q);
    if (!options_.contacts) {
      collisions_.check(probe_.world, probe_.rules, held, options_.penetration_tolerance, state_.t,
                        next_waypoint, problems_);
      return true;
    }
    ContactPair pair;
    Vector3d push;
    double depth = 0;
    if (probe_.rules.deepest_penetration(probe_.world, held, &pair, &push, &depth) &&
        depth > tolerance) {
      last_pair_ = pair;
      free = false;
    }
    return free;
  };
  const std::optional<IkResult> failure =
      for_each_motion_step(robot_, q_from, q_to, next_motion(), options_.motion, visit);
  if (failure) {
    state_.last_reject_message = failure->message(robot_);
    return false;
  }
  return free;
}

Motion TeachSession::next_motion() const {
  // Straight when the held part is on a hole's axis at the last waypoint and
  // stays on the same axis: both ends lie on the line, so the straight TCP
  // line keeps the part on it.
  const AuxState& aux = aux_.state();
  const bool on_axis = aux.mode == AuxState::Mode::Constrained && cell_.gripper.held >= 0;
  return on_axis && aux.hole_object == on_axis_hole_ && !program_.waypoints.empty()
             ? Motion::Straight
             : Motion::Joint;
}

bool TeachSession::try_pose(const Isometry3d& X_WT, Joints& q_out, RejectReason& reason) {
  const IkResult ik = solve_ik(robot_, X_WT, state_.q);
  if (!ik.ok()) {
    reason = reason_of(ik);
    state_.last_reject_message = ik.message(robot_);
    return false;
  }
  if (options_.contacts && !configuration_free(ik.q)) {
    reason = RejectReason::Contact;
    return false;
  }
  q_out = ik.q;
  return true;
}

void TeachSession::step(const hand::HandSample& sample) {
  const double dt = started_ ? std::max(0.0, sample.t - state_.t) : 0.0;
  if (!started_)
    start_time_ = sample.t;
  started_ = true;
  state_.t = sample.t;
  ++counters_.samples;
  state_.last_reject = RejectReason::None;
  state_.last_reject_message.clear();

  // A dropout: hold still; keep the binding for a while, then let go.
  if (!sample.valid) {
    ++counters_.dropouts;
    state_.sensor_valid = false;
    if (state_.bound && sample.t - last_valid_t_ > options_.dropout_hold) {
      state_.bound = false;
      last_goal_.reset();
      aux_.reset();
      state_.aux = aux_.state();
    }
    run_gripper(dt, sample);
    return;
  }
  state_.sensor_valid = true;
  // A long gap since the last valid sample restarts the filter.
  if (options_.filter && sample.t - last_valid_t_ > options_.filter_reset_gap)
    filter_.reset();
  last_valid_t_ = sample.t;

  // Step 1: pose the operator's hand (filtered palm when asked).
  hand::HandSample s = sample;
  if (options_.filter)
    s.X_WP = filter_.filter(sample.t, sample.X_WP);
  state_.X_WP = s.X_WP;
  state_.gesture = gesture_.update(s);
  state_.hand = hand::pose_hand(hand_model_, s);

  // Step 2: bind or unbind.
  bind_or_unbind();

  // Steps 3-6: the bound palm's pose is the goal of the tool centre point.
  if (state_.bound)
    follow_goal(state_.X_WP * state_.X_PT);

  run_gripper(dt, sample);
}

void TeachSession::bind_or_unbind() {
  if (!state_.bound) {
    // Paper section 3.2: binding needs the palm's box to touch the robot
    // hand's box; the nearest approach is kept for the summary.
    const AlignedBox3d palm = hand::palm_box_world(state_.hand);
    const AlignedBox3d robot_hand = cell_.hand_box();
    nearest_approach_ =
        std::min(nearest_approach_, std::sqrt(palm.squaredExteriorDistance(robot_hand)));
    if (state_.gesture == hand::Gesture::Grasp && palm.intersects(robot_hand)) {
      state_.bound = true;
      state_.X_PT = state_.X_WP.inverse() * cell_.frames.X_WT;
      ++counters_.bindings;
    }
  } else if (state_.bound && state_.gesture == hand::Gesture::Open) {
    state_.bound = false;
    last_goal_.reset();
    aux_.reset();
    state_.aux = aux_.state();
  }
}

Isometry3d TeachSession::constrain_goal(const Isometry3d& X_WT_operator) {
  Isometry3d goal = X_WT_operator;
  // Auxiliary lines: the held part's goal is constrained to the hole's axis.
  const int held = cell_.gripper.held;
  if (held < 0) {
    aux_.reset();
    state_.aux = aux_.state();
    return goal;
  }
  for (size_t i = 0; i < object_poses_.size(); ++i)
    object_poses_[i] = object_pose(static_cast<int>(i));
  const Isometry3d& X_TO = cell_.gripper.X_TO;
  bool captured = false;
  const Isometry3d X_WO_goal =
      aux_.constrain(held, object_pose(held), goal * X_TO, object_poses_, &captured);
  if (captured)
    ++counters_.aux_captures;
  goal = X_WO_goal * X_TO.inverse();
  if (aux_.state().mode != AuxState::Mode::Free && !aux_.lines(held).segments.empty()) {
    // The 5-axis projection may turn the part about the vertical; shift the
    // tool so the part's axis point stays where the constraint put it.
    const Vector3d p_O = aux_.lines(held).segments.front().a;
    const Vector3d want = X_WO_goal * p_O;
    for (int k = 0; k < 4; ++k) {
      const Isometry3d P = project_to_5dof(goal, state_.q[0]);
      goal = P;
      goal.translation() += want - (P * X_TO) * p_O;
    }
  }
  state_.aux = aux_.state();
  return goal;
}

void TeachSession::follow_goal(const Isometry3d& X_WT_operator) {
  // The hand is still when its goal barely moved since the last sample.
  const double dt = state_.t - last_goal_t_;
  const bool hand_still =
      last_goal_ && dt > 0 &&
      (X_WT_operator.translation() - last_goal_->translation()).norm() < kStillHandSpeed * dt &&
      Eigen::AngleAxisd(last_goal_->linear().transpose() * X_WT_operator.linear()).angle() <
          kStillHandTurnRate * dt;
  last_goal_ = X_WT_operator;
  last_goal_t_ = state_.t;
  const Isometry3d goal = constrain_goal(X_WT_operator);

  // Step 4-6: project to five axes, solve, check ranges and contacts, move.
  const Isometry3d target = project_to_5dof(goal, state_.q[0]);
  Joints q;
  RejectReason reason = RejectReason::None;
  if (try_pose(target, q, reason) && motion_free(q)) {
    move_to(q);
    return;
  }
  apply(state_.q);
  if (reason == RejectReason::None)
    reason = RejectReason::Contact;  // blocked on the way
  if (reason != RejectReason::Contact) {
    state_.last_reject = reason;
    (reason == RejectReason::JointLimit ? counters_.joint_limit : counters_.out_of_reach)++;
    note_reject(reason, {}, state_.last_reject_message);
    return;
  }
  // Cut back and slid; a contact is a rest when the hand is still and the
  // robot stays where it was (nothing was refused that the operator did).
  const std::vector<std::string> pair{cell_.world.name(last_pair_.a), cell_.world.name(last_pair_.b)};
  const Vector3d p_WT_before = cell_.frames.X_WT.translation();
  slide_along_contact(target);
  if (hand_still && (cell_.frames.X_WT.translation() - p_WT_before).norm() < kRestTravel) {
    ++counters_.rests;
    return;
  }
  ++counters_.contact;
  state_.last_reject = RejectReason::Contact;
  state_.last_reject_message = "contact";
  note_reject(RejectReason::Contact, pair, "a motion cut back at first contact");
}

void TeachSession::slide_along_contact(const Isometry3d& target) {
  // A contact: cut the motion back to first contact, then slide the rest of it
  // along the touched face. The slid pose is pushed out of anything it
  // penetrates (along the contact normals, by the depths: a proxy that stays
  // on the faces, as haptic rendering's god-object does), so pushing a held
  // part into a corner leaves it touching both faces.
  const int held = cell_.gripper.held;
  const Joints q_start = state_.q;
  const Isometry3d X_start = cell_.frames.X_WT;
  const auto pose_at = [&](double s) {
    return interpolate_pose(X_start, target.translation(), target.linear(), s, q_start[0]);
  };
  // First contact along the commanded motion, by bisection.
  double lo = 0, hi = 1;
  Joints q, q_contact = q_start;
  RejectReason reason = RejectReason::None;
  const double length = std::max((target.translation() - X_start.translation()).norm(), 1e-9);
  while ((hi - lo) * length > options_.contact_resolution) {
    const double mid = 0.5 * (lo + hi);
    if (try_pose(pose_at(mid), q, reason)) {
      lo = mid;
      q_contact = q;
    } else {
      hi = mid;
    }
  }
  const Isometry3d contact_pose = pose_at(lo);
  // The face touched: the push direction out of it, just past first contact.
  Vector3d normal = Vector3d::Zero();
  if (const IkResult ik = solve_ik(robot_, pose_at(hi), q_start); ik.ok()) {
    ContactPair pair;
    double depth = 0;
    configuration_free(ik.q);
    probe_.rules.deepest_penetration(probe_.world, held, &pair, &normal, &depth);
  }
  apply(q_contact);
  Joints q_slid;
  const bool slid = normal.norm() > 0.5 && slide_pose(contact_pose, target, normal, q_slid);
  // The motion recorded runs from the start; it must pass as verification replays it.
  apply(q_start);
  if (slid && motion_free(q_slid))
    move_to(q_slid);
  else if (lo > 0 && motion_free(q_contact))
    move_to(q_contact);
}

bool TeachSession::slide_pose(const Isometry3d& contact_pose, const Isometry3d& target,
                              const Vector3d& normal, Joints& q_slid) {
  // The rest of the motion without its part into the face.
  const int held = cell_.gripper.held;
  const Joints q_contact = state_.q;
  Vector3d rest = target.translation() - contact_pose.translation();
  if (rest.dot(normal) < 0)
    rest -= rest.dot(normal) * normal;
  Isometry3d proxy = contact_pose;
  proxy.translation() += rest;
  proxy = project_to_5dof(proxy, q_contact[0]);
  // Push the slid pose out of what it penetrates.
  bool resolved = false;
  for (int iter = 0; iter < kMaxSlideIterations && rest.norm() > options_.contact_resolution;
       ++iter) {
    const IkResult ik = solve_ik(robot_, proxy, q_contact);
    if (!ik.ok())
      break;
    configuration_free(ik.q);
    ContactPair pair;
    Vector3d push;
    double depth = 0;
    if (!probe_.rules.deepest_penetration(probe_.world, held, &pair, &push, &depth)) {
      resolved = true;
      q_slid = ik.q;
      break;
    }
    proxy.translation() += push * (depth + 0.1 * options_.contact_resolution);
    proxy = project_to_5dof(proxy, q_contact[0]);
  }
  apply(q_contact);
  if (!resolved)
    return false;
  // The way from the contact to the slid pose must be free too.
  Joints q;
  RejectReason reason;
  bool path_free = true;
  for (int k = 1; k < kSlidePathChecks && path_free; ++k)
    path_free = try_pose(interpolate_pose(contact_pose, proxy.translation(), proxy.linear(),
                                          static_cast<double>(k) / kSlidePathChecks, q_contact[0]),
                         q, reason);
  apply(q_contact);
  return path_free;
}

void TeachSession::move_to(const Joints& q) {
  apply(q);
  record_waypoint();
}

void TeachSession::run_gripper(double dt, const hand::HandSample& sample) {
  // The keys (paper section 3.3: a pre-determined key closes the fingers).
  // They act bound or not, as the drive unit's keys do.
  if (sample.grip_open)
    open_gripper_now();
  else if (sample.grip_close && cell_.gripper.held < 0)
    close_gripper_now();
  animate_fingers(dt);
}

void TeachSession::close_gripper_now() {
  // GC: the fingers close until they touch (sim/gripper.hpp), here and now.
  const int held = cell_.close();
  apply(state_.q);
  const std::string name = held >= 0 ? scene_.objects[held].name : std::string();
  if (held >= 0)
    ++counters_.grasps;
  record_event(GripperAction::Close, name);
  const std::string unbound = state_.bound ? "" : " (pressed while the robot's hand was not bound)";
  if (held >= 0)
    note("grasp", {name}, "grasped " + name + unbound);
  else
    note("grasp", {}, "the fingers closed on nothing" + unbound);
}

void TeachSession::open_gripper_now() {
  // GO opens the fingers fully at once (the real hand does): refused while a
  // finger would strike something, so that verification's replay of GO passes.
  if (options_.contacts) {
    probe_.copy_state_from(cell_);
    probe_.open();
    const std::optional<ContactPair> hit = probe_.rules.first_collision(probe_.world, -1);
    probe_.copy_state_from(cell_);
    if (hit) {
      const std::string a = cell_.world.name(hit->a), b = cell_.world.name(hit->b);
      ++counters_.gripper_blocked;
      state_.last_reject = RejectReason::GripperBlocked;
      state_.last_reject_message = "opening the gripper here would drive " + a + " into " + b;
      note_reject(RejectReason::GripperBlocked, {a, b},
                  state_.last_reject_message + "; move the part to where the jaws can open");
      return;
    }
  }
  const int held = cell_.gripper.held;
  const std::string name = held >= 0 ? scene_.objects[held].name : std::string();
  const Release r = cell_.open();
  aux_.reset();
  state_.aux = aux_.state();
  apply(state_.q);
  record_event(GripperAction::Open, name);
  const std::string unbound = state_.bound ? "" : " (pressed while the robot's hand was not bound)";
  note("release", name.empty() ? std::vector<std::string>{} : std::vector<std::string>{name},
       (name.empty() ? std::string("opened holding nothing") : "released " + name) + unbound);
  Problem drop;
  if (dropped_problem(scene_, r, state_.t, static_cast<int>(program_.waypoints.size()) - 1,
                      options_.drop_tolerance, &drop)) {
    problems_.push_back(drop);
    note("drop", {name}, drop.message);
  }
  if (!options_.contacts)
    collisions_.check(cell_.world, cell_.rules, -1, options_.penetration_tolerance, state_.t,
                      static_cast<int>(program_.waypoints.size()) - 1, problems_);
}

void TeachSession::animate_fingers(double dt) {
  // The fingers as drawn follow the simulated ones at the gripper's speed.
  GripperState& g = cell_.gripper;
  const double step = 0.5 * options_.grip_speed * dt;
  bool moving = false;
  for (int f = 0; f < 2; ++f) {
    const double d = g.travel[f] - state_.shown_travel[f];
    state_.shown_travel[f] += std::clamp(d, -step, step);
    moving = moving || std::abs(g.travel[f] - state_.shown_travel[f]) > 0;
  }
  g.motion = !moving ? GripperState::Motion::Idle
             : state_.shown_travel[0] + state_.shown_travel[1] > g.opening()
                 ? GripperState::Motion::Closing
                 : GripperState::Motion::Opening;
  state_.gripper.motion = g.motion;
}

void TeachSession::record_waypoint() {
  Waypoint w;
  w.t = state_.t;
  w.q = state_.q;
  w.pose = tool_pose5(robot_, state_.q);
  w.opening = cell_.gripper.opening();
  if (cell_.gripper.held >= 0)
    w.held = scene_.objects[cell_.gripper.held].name;
  w.motion = next_motion();
  const AuxState& aux = aux_.state();
  on_axis_hole_ = aux.mode == AuxState::Mode::Constrained && cell_.gripper.held >= 0
                      ? aux.hole_object
                      : -1;
  program_.waypoints.push_back(w);
  ++counters_.waypoints;
  if (on_waypoint)
    on_waypoint(program_.waypoints.back());
}

void TeachSession::record_event(GripperAction action, const std::string& object) {
  // An event happens at a waypoint: record the present configuration if the
  // last waypoint is not it.
  const bool same = !program_.waypoints.empty() && program_.waypoints.back().q == state_.q &&
                    std::abs(program_.waypoints.back().opening - cell_.gripper.opening()) < 1e-9;
  if (!same)
    record_waypoint();
  GripperEvent e;
  e.t = state_.t;
  e.waypoint = static_cast<int>(program_.waypoints.size()) - 1;
  e.action = action;
  e.object = object;
  if (action == GripperAction::Close)
    e.grip = options_.grip;
  program_.events.push_back(e);
  if (on_event)
    on_event(e);
}

void TeachSession::note(const std::string& kind, std::vector<std::string> objects,
                        const std::string& reason, const std::string& cause) {
  if (static_cast<int>(events_.size()) >= options_.max_events) {
    ++events_dropped_;
    return;
  }
  events_.push_back({state_.t, state_.t, kind, cause, std::move(objects), reason, 1});
}

void TeachSession::note_reject(RejectReason reason, std::vector<std::string> objects,
                               const std::string& message) {
  // A streak: the same cause on the same parts, samples less than kStreakGap apart.
  const std::string cause(to_string(reason));
  const std::string kind = reason == RejectReason::Contact ? "contact" : "rejected";
  if (streak_event_ >= 0) {
    TeachEvent& e = events_[streak_event_];
    if (e.kind == kind && e.cause == cause && e.objects == objects &&
        state_.t - e.t_end <= kStreakGap) {
      e.t_end = state_.t;
      ++e.samples;
      return;
    }
  }
  const bool kept = static_cast<int>(events_.size()) < options_.max_events;
  note(kind, std::move(objects), message.empty() ? cause : message, cause);
  streak_event_ = kept ? static_cast<long>(events_.size()) - 1 : -1;
}

std::vector<Problem> TeachSession::problems() const {
  std::vector<Problem> out = problems_;
  const int last = static_cast<int>(program_.waypoints.size()) - 1;
  for (Problem& p : floating_problems(scene_, cell_.world, cell_.gripper.held, state_.t, last,
                                      options_.resting_tolerance))
    out.push_back(std::move(p));
  for (Problem& p : unmet_goal_problems(goals(), state_.t, last))
    out.push_back(std::move(p));
  return out;
}

std::vector<GoalResult> TeachSession::goals() const {
  return check_goals(scene_, cell_.world, options_.resting_tolerance);
}

std::vector<ContactPair> TeachSession::touching_pairs(double margin) const {
  std::vector<ContactPair> out;
  const CollisionWorld& world = cell_.world;
  const int held = cell_.gripper.held;
  const int n = world.num_bodies();
  for (int a = 0; a < n; ++a) {
    const bool moving =
        a < world.num_robot_bodies() || (held >= 0 && a == world.object_body(held));
    if (!moving)
      continue;
    for (int b = world.num_robot_bodies(); b < n; ++b) {
      if (b == a || (a < world.num_robot_bodies() && held >= 0 && b == world.object_body(held)))
        continue;
      AlignedBox3d grown = world.aabb(a);
      grown.min().array() -= margin;
      grown.max().array() += margin;
      if (!grown.intersects(world.aabb(b)))
        continue;
      if (world.distance(a, b) < margin)
        out.push_back({a, b});
    }
  }
  return out;
}

}  // namespace vdt
