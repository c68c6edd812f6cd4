#include "vdt/teach/session.hpp"

#include <algorithm>
#include <cmath>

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

}  // namespace

TeachSession::TeachSession(RobotModel robot, Scene scene, TeachOptions options)
    : robot_(std::move(robot)),
      scene_(std::move(scene)),
      options_(options),
      gesture_(options.gesture),
      filter_(options.filter_params) {
  check_scene_start(robot_, scene_);
  world_ = std::make_unique<CollisionWorld>(robot_, scene_.objects);
  rules_ = std::make_unique<RobotCollisionRules>(robot_, *world_);
  aux_ = AuxLineConstraint(scene_, options_.aux);
  object_poses_.resize(scene_.objects.size());
  frames_.resize(robot_);
  state_.gripper.travel = {0.5 * robot_.max_opening, 0.5 * robot_.max_opening};
  apply(scene_.initial_joints);
  state_.hand = hand::pose_hand(hand_model_, hand::HandSample{});
  // The program's header.
  program_.robot_name = robot_.name;
  program_.robot_hash = robot_.content_hash;
  program_.tool_length = robot_.dims.tool_length;
  program_.scene = scene_.json;
}

void TeachSession::apply(const Joints& q) {
  state_.q = q;
  forward_kinematics(robot_, q, state_.gripper.travel, frames_);
  world_->set_robot(frames_);
  pose_held_object();
}

void TeachSession::pose_held_object() {
  if (state_.gripper.held >= 0)
    world_->set_pose(world_->object_body(state_.gripper.held), frames_.X_WT * state_.gripper.X_TO);
}

bool TeachSession::configuration_free(const Joints& q) {
  forward_kinematics(robot_, q, state_.gripper.travel, frames_);
  world_->set_robot(frames_);
  pose_held_object();
  return !rules_->first_collision(*world_, state_.gripper.held).has_value();
}

bool TeachSession::path_free(const Isometry3d& from, const Isometry3d& to) {
  // Intermediate poses at most kPathStep apart, so nothing is passed through.
  constexpr double kPathStep = 0.002;
  const int n = static_cast<int>((to.translation() - from.translation()).norm() / kPathStep);
  const Joints q_keep = state_.q;
  bool free = true;
  for (int k = 1; k <= n && free; ++k) {
    Joints q;
    RejectReason reason;
    free = try_pose(interpolate_pose(from, to.translation(), to.linear(),
                                     static_cast<double>(k) / (n + 1), q_keep[0]),
                    q, reason);
  }
  return free;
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
  if (!state_.bound && state_.gesture == hand::Gesture::Grasp) {
    // Paper section 3.2: the palm's box touches the robot hand's box.
    if (hand::palm_box_world(state_.hand).intersects(world_->aabb(robot_.hand_index))) {
      state_.bound = true;
      state_.X_PT = state_.X_WP.inverse() * frames_.X_WT;
      ++counters_.bindings;
    }
  } else if (state_.bound && state_.gesture == hand::Gesture::Open) {
    state_.bound = false;
    aux_.reset();
    state_.aux = aux_.state();
  }
}

void TeachSession::follow_goal(const Isometry3d& X_WT_operator) {
  Isometry3d goal = X_WT_operator;

  // Auxiliary lines: the held part's goal is constrained to the hole's axis.
  const int held = state_.gripper.held;
  if (held >= 0) {
    for (size_t i = 0; i < object_poses_.size(); ++i)
      object_poses_[i] = object_pose(static_cast<int>(i));
    const Isometry3d& X_TO = state_.gripper.X_TO;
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
  } else {
    aux_.reset();
  }
  state_.aux = aux_.state();

  // Step 4-6: project to five axes, solve, check ranges and contacts, move.
  const Isometry3d target = project_to_5dof(goal, state_.q[0]);
  Joints q;
  RejectReason reason = RejectReason::None;
  const Isometry3d X_now = frames_.X_WT;
  if (try_pose(target, q, reason) && path_free(X_now, target)) {
    apply(q);
    record_waypoint();
    return;
  }
  apply(state_.q);
  if (reason == RejectReason::None)
    reason = RejectReason::Contact;  // blocked on the way
  if (reason != RejectReason::Contact) {
    state_.last_reject = reason;
    (reason == RejectReason::JointLimit ? counters_.joint_limit : counters_.out_of_reach)++;
    return;
  }

  // A contact: cut the motion back to first contact, then slide the rest of it
  // along the touched face. The slid pose is pushed out of anything it
  // penetrates (along the contact normals, by the depths: a proxy that stays
  // on the faces, as haptic rendering's god-object does), so pushing a held
  // part into a corner leaves it touching both faces.
  ++counters_.contact;
  state_.last_reject = RejectReason::Contact;
  state_.last_reject_message = "contact";
  const Joints q_start = state_.q;
  const Isometry3d X_start = frames_.X_WT;
  const auto pose_at = [&](double s) {
    return interpolate_pose(X_start, target.translation(), target.linear(), s, q_start[0]);
  };
  // First contact along the commanded motion, by bisection.
  double lo = 0, hi = 1;
  Joints q_contact = q_start;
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
  {
    const IkResult ik = solve_ik(robot_, pose_at(hi), q_start);
    ContactPair pair;
    double depth = 0;
    if (ik.ok()) {
      configuration_free(ik.q);
      rules_->deepest_penetration(*world_, held, &pair, &normal, &depth);
    }
  }
  apply(q_contact);
  bool slid = false;
  if (normal.norm() > 0.5) {
    // The rest of the motion without its part into the face.
    Vector3d rest = target.translation() - contact_pose.translation();
    if (rest.dot(normal) < 0)
      rest -= rest.dot(normal) * normal;
    Isometry3d proxy = contact_pose;
    proxy.translation() += rest;
    proxy = project_to_5dof(proxy, q_contact[0]);
    // Push the slid pose out of what it penetrates.
    Joints q_proxy = q_contact;
    bool resolved = false;
    for (int iter = 0; iter < 16 && rest.norm() > options_.contact_resolution; ++iter) {
      const IkResult ik = solve_ik(robot_, proxy, q_contact);
      if (!ik.ok())
        break;
      configuration_free(ik.q);
      ContactPair pair;
      Vector3d push;
      double depth = 0;
      if (!rules_->deepest_penetration(*world_, held, &pair, &push, &depth)) {
        resolved = true;
        q_proxy = ik.q;
        break;
      }
      proxy.translation() += push * (depth + 0.1 * options_.contact_resolution);
      proxy = project_to_5dof(proxy, q_contact[0]);
    }
    apply(q_contact);
    // The way from the contact to the slid pose must be free too.
    if (resolved) {
      bool path_free = true;
      constexpr int kChecks = 4;
      for (int k = 1; k < kChecks && path_free; ++k)
        path_free = try_pose(interpolate_pose(contact_pose, proxy.translation(), proxy.linear(),
                                              static_cast<double>(k) / kChecks, q_contact[0]),
                             q, reason);
      apply(q_contact);
      if (path_free) {
        apply(q_proxy);
        slid = true;
      }
    }
  }
  if (slid || lo > 0)
    record_waypoint();
}

void TeachSession::run_gripper(double dt, const hand::HandSample& sample) {
  GripperState& g = state_.gripper;
  const double half_max = 0.5 * robot_.max_opening;
  // The keys (paper section 3.3: a pre-determined key closes the fingers).
  if (sample.grip_open) {
    const std::string released = g.held >= 0 ? scene_.objects[g.held].name : std::string();
    if (g.held >= 0)
      release();
    g.motion = GripperState::Motion::Opening;
    g.touching = {false, false};
    record_event(GripperAction::Open, released);
  } else if (sample.grip_close && g.held < 0 && g.motion != GripperState::Motion::Closing) {
    g.motion = GripperState::Motion::Closing;
    g.touching = {false, false};
    g.touched_object = {-1, -1};
  }

  if (g.motion == GripperState::Motion::Closing) {
    // Each finger moves towards the other until it touches an object.
    const bool done = close_fingers(robot_, *world_, state_.q, g, 0.5 * options_.grip_speed * dt,
                                    options_.contact_resolution, frames_);
    apply(state_.q);
    if (done) {
      g.motion = GripperState::Motion::Idle;
      if (attach_grasped(robot_, scene_, *world_, frames_.X_WT, g) >= 0)
        ++counters_.grasps;
      record_event(GripperAction::Close, g.held >= 0 ? scene_.objects[g.held].name : std::string());
    }
  } else if (g.motion == GripperState::Motion::Opening) {
    for (int f = 0; f < 2; ++f)
      g.travel[f] = std::min(half_max, g.travel[f] + 0.5 * options_.grip_speed * dt);
    if (g.travel[0] >= half_max && g.travel[1] >= half_max)
      g.motion = GripperState::Motion::Idle;
    apply(state_.q);
  }
}

void TeachSession::release() {
  GripperState& g = state_.gripper;
  const int o = g.held;
  g.held = -1;
  aux_.reset();
  state_.aux = aux_.state();
  settle_object(*world_, o, options_.contact_resolution);
}

void TeachSession::record_waypoint() {
  Waypoint w;
  w.t = state_.t;
  w.q = state_.q;
  w.pose = tool_pose5(robot_, state_.q);
  w.opening = state_.gripper.opening();
  if (state_.gripper.held >= 0)
    w.held = scene_.objects[state_.gripper.held].name;
  program_.waypoints.push_back(w);
  ++counters_.waypoints;
  if (on_waypoint)
    on_waypoint(program_.waypoints.back());
}

void TeachSession::record_event(GripperAction action, const std::string& object) {
  // An event happens at a waypoint: record the present configuration if the
  // last waypoint is not it.
  const bool same = !program_.waypoints.empty() && program_.waypoints.back().q == state_.q &&
                    std::abs(program_.waypoints.back().opening - state_.gripper.opening()) < 1e-9;
  if (!same)
    record_waypoint();
  GripperEvent e;
  e.t = state_.t;
  e.waypoint = static_cast<int>(program_.waypoints.size()) - 1;
  e.action = action;
  e.object = object;
  program_.events.push_back(e);
  if (on_event)
    on_event(e);
}

std::vector<ContactPair> TeachSession::touching_pairs(double margin) const {
  std::vector<ContactPair> out;
  const int held = state_.gripper.held;
  const int n = world_->num_bodies();
  for (int a = 0; a < n; ++a) {
    const bool moving =
        a < world_->num_robot_bodies() || (held >= 0 && a == world_->object_body(held));
    if (!moving)
      continue;
    for (int b = world_->num_robot_bodies(); b < n; ++b) {
      if (b == a || (a < world_->num_robot_bodies() && held >= 0 && b == world_->object_body(held)))
        continue;
      AlignedBox3d grown = world_->aabb(a);
      grown.min().array() -= margin;
      grown.max().array() += margin;
      if (!grown.intersects(world_->aabb(b)))
        continue;
      if (world_->distance(a, b) < margin)
        out.push_back({a, b});
    }
  }
  return out;
}

}  // namespace vdt
