// The physical run: the MJCF model loaded from memory, the arm driven along
// the schedule step by step, the jaws' force, and the physical checks.

#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include "vdt/core/error.hpp"
#include "vdt/core/units.hpp"
#include "vdt/physics/mjcf.hpp"
#include "vdt/physics/physics.hpp"
#include "vdt/physics/schedule.hpp"
#include "vdt/program/segment.hpp"
#include "vdt/program/timing.hpp"
#include "vdt/sim/cell.hpp"
#include "vdt/world/collision.hpp"

namespace vdt::physics {

using namespace internal;

namespace {

// Jaws slower than this after GC have stopped on what they touch [m/s] ...
constexpr double kStallSpeed = 0.001;
// ... and when stopped so for this long [s], press on it: its hold starts.
constexpr double kStallTime = 0.05;
// Contacts MuJoCo finds deeper than this are measured on the exact shapes
// (overlap_depth) [m]: 0.05 mm, a tenth of the overlap the differential
// test compares.
constexpr double kMeasuredOverlap = 5e-5;
// Size of MuJoCo's error message buffer.
constexpr int kErrorSize = 1024;
// The name of the model file in the virtual file system.
constexpr const char* kModelFile = "vdt-cell.xml";

// MuJoCo's last warning on this thread. MuJoCo would otherwise print its
// warnings and append them to MUJOCO_LOG.TXT in the working directory; vdt
// reads its warning counters after each step and names the text in its error.
thread_local std::string t_mujoco_warning;

void keep_mujoco_warning(const char* message) { t_mujoco_warning = message; }

// Routes MuJoCo's warnings to keep_mujoco_warning, once for the process.
void route_mujoco_warnings() {
  static std::once_flag once;
  std::call_once(once, [] { mju_user_warning = keep_mujoco_warning; });
}

std::string mm(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f mm", m_to_mm(m));
  return buf;
}

// How far a part turned from R0 to R1 [rad], about the axes its shape can
// tell apart: a cylinder spinning about its own axis has not turned (only the
// tilt of its axis counts), nor has a ball rolling (whether it left its
// support is checked apart); any other part by its whole rotation.
double turned_angle(const SceneObject& o, const Matrix3d& R0, const Matrix3d& R1) {
  if (o.shape == ObjectShape::Sphere)
    return 0;
  if (o.shape == ObjectShape::Cylinder)
    return std::acos(std::clamp(R0.col(2).dot(R1.col(2)), -1.0, 1.0));
  return rotation_angle_between(R0, R1);
}

// The widest radius of a block's modelled hole [m]: the polygon of wedges
// circumscribes the round hole, so its corners lie a little outside it.
double modelled_hole_radius(const SceneObject& block) {
  double r = block.hole_radius;
  bool first = true;
  for (const CollisionShape& s : object_shapes(block)) {
    if (s.kind != CollisionShape::Kind::Convex)
      continue;
    for (const Vector3d& v : s.vertices_G) {
      const double radial = ((s.X_BG * v).head<2>() - block.hole_offset).norm();
      r = first ? radial : std::min(r, radial);
      first = false;
    }
  }
  return std::max(r, block.hole_radius);
}

// The scene's goals as judged on the physical end state: a part in a hole
// with radial clearance (the modelled hole's radius less the part's) comes
// to rest anywhere within that clearance of the hole's axis, wherever the
// program let it go, so an `inside` goal accepts an axis offset up to the
// clearance when the goal's own tolerance is tighter. The replay keeps the
// goal's tolerance.
Scene physical_goals(const Scene& scene) {
  Scene s = scene;
  for (Goal& g : s.goals) {
    if (g.type != GoalType::Inside)
      continue;
    const SceneObject& part = scene.objects[scene.find(g.object)];
    const SceneObject& hole = scene.objects[scene.find(g.hole)];
    const double hole_radius = modelled_hole_radius(hole);
    if (part.shape == ObjectShape::Cylinder && hole_radius > part.radius)
      g.tolerance = std::max(g.tolerance, hole_radius - part.radius);
  }
  return s;
}

// A part let go, watched until the end.
struct Released {
  int object = -1;
  int waypoint = -1;
  double t = 0;
  Matrix3d R_WO = Matrix3d::Identity();  // at the release
  Vector3d p_WC = Vector3d::Zero();      // its centre of mass at the release [m]
  std::vector<int> support;              // bodies it rests on after GO
};

class Simulation {
 public:
  Simulation(const Program& program, const Scene& scene, const RobotModel& robot,
             const PhysicsOptions& options)
      : program_(program), scene_(scene), robot_(robot), options_(options),
        world_(robot, scene.objects) {
    load(write_mjcf(scene, robot, options));
    find_ids();
    compensate_gravity();
    frames_now_.resize(robot);
    frames_next_.resize(robot);
  }
  ~Simulation() {
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  PhysicsResult run();

 private:
  void load(const std::string& xml);
  void find_ids();
  void compensate_gravity();
  void set_force(int level);
  void step(const Joints& q, const Joints& q_next, int waypoint);
  void drive_arm(const Joints& q, const Joints& q_next);
  int steps_for(double duration);
  bool run_move(const ScheduleItem& item);
  void run_close(const ScheduleItem& item);
  void run_open(const ScheduleItem& item);
  int grasped_object() const;
  void take_hold(int object);
  std::vector<int> contacts_of(int body) const;
  Isometry3d body_pose(int body) const;
  Vector3d centre_of_mass(int body) const;
  void watch_hold(int waypoint);
  void track_overlap();
  int scene_object(int body) const;
  double overlap_depth(const mjContact& c);
  void check_releases();
  void check_displacements();
  void check_motion();
  void check_jams(const CollisionWorld& world);
  void finish(const Cell& cell);

  const Program& program_;
  const Scene& scene_;
  const RobotModel& robot_;
  const PhysicsOptions& options_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  int hand_body_ = -1, hand_qpos_ = -1, hand_dof_ = -1;
  std::array<int, 2> actuator_{-1, -1};
  int jaw_qpos_ = -1, jaw_dof_ = -1;
  std::array<int, 2> jaw_body_{-1, -1};
  CollisionWorld world_;  // the replay's shapes, posed where MuJoCo has the parts, for overlaps
  std::vector<int> object_body_;            // per scene object
  std::vector<std::pair<int, int>> mocap_;  // (component, mocap index)
  RobotFrames frames_now_, frames_next_;
  Joints q_{};
  double jaw_target_ = 0, jaw_goal_ = 0;      // slide positions [m]; 0 = open
  int held_ = -1;                             // object held, -1 = none
  Isometry3d X_HO_ = Isometry3d::Identity();  // held part in the hand at the grasp
  Vector3d p_HC_ = Vector3d::Zero();          // its centre of mass in the hand
  int slip_problem_ = -1;                     // index of this hold's slip problem
  GripForce grip_;                            // the last GC's GP (the jaws open with it)
  bool closing_ = false;                      // since a GC, until the GO
  double stalled_ = 0;                        // how long the closing jaws have stood still [s]
  std::vector<Released> released_;
  PhysicsResult result_;
  double unit_time_ = 0;  // the unit's clock at the end of the items run so far [s]
};

void Simulation::load(const std::string& xml) {
  route_mujoco_warnings();
  t_mujoco_warning.clear();
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), kModelFile, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("MuJoCo: cannot hold the model in its virtual file system");
  const int file = mj_findFileVFS(vfs.get(), kModelFile);
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[file]));
  char error[kErrorSize] = "";
  m_ = mj_loadXML(kModelFile, vfs.get(), error, kErrorSize);
  mj_deleteVFS(vfs.get());
  if (!m_)
    throw std::runtime_error(std::string("MuJoCo refused the cell's model: ") + error);
  d_ = mj_makeData(m_);
}

// The driven hand and its jaws carry their own weight (as the arm's motors
// do): without this, each step the contact solver would see them fall by
// g * dt before the hand is put back on its path, and a held part would lag.
void Simulation::compensate_gravity() {
  for (int b : {hand_body_, jaw_body_[0], jaw_body_[1]})
    for (int i = 0; i < 3; ++i)
      d_->xfrc_applied[6 * b + i] = -m_->body_mass[b] * m_->opt.gravity[i];
}

void Simulation::find_ids() {
  const auto id = [&](int type, const std::string& name) {
    const int i = mj_name2id(m_, type, name.c_str());
    if (i < 0)
      throw std::logic_error("MJCF model lacks " + name);
    return i;
  };
  hand_body_ = id(mjOBJ_BODY, robot_body_name(robot_.components[robot_.hand_index].name));
  const int hand_joint = id(mjOBJ_JOINT, kHandJoint);
  hand_qpos_ = m_->jnt_qposadr[hand_joint];
  hand_dof_ = m_->jnt_dofadr[hand_joint];
  const int jaw = id(mjOBJ_JOINT, kJawJoint[0]);
  jaw_qpos_ = m_->jnt_qposadr[jaw];
  jaw_dof_ = m_->jnt_dofadr[jaw];
  for (int side = 0; side < 2; ++side) {
    jaw_body_[side] =
        id(mjOBJ_BODY, robot_body_name(robot_.components[robot_.finger_index[side]].name));
    actuator_[side] = id(mjOBJ_ACTUATOR, kJawActuator[side]);
  }
  for (const SceneObject& o : scene_.objects)
    object_body_.push_back(id(mjOBJ_BODY, object_body_name(o.name)));
  for (size_t c = 0; c < robot_.components.size(); ++c) {
    const int b = mj_name2id(m_, mjOBJ_BODY, robot_body_name(robot_.components[c].name).c_str());
    if (b >= 0 && m_->body_mocapid[b] >= 0)
      mocap_.emplace_back(static_cast<int>(c), m_->body_mocapid[b]);
  }
}

void Simulation::set_force(int level) {
  const double force = grip_force_at(robot_, level);
  for (int a : actuator_) {
    m_->actuator_forcerange[2 * a] = -force;
    m_->actuator_forcerange[2 * a + 1] = force;
  }
}

// Puts the arm at q, moving towards q_next in one step: mocap poses for the
// links, position and velocity of the driven hand.
void Simulation::drive_arm(const Joints& q, const Joints& q_next) {
  const double open = robot_.max_opening;
  forward_kinematics(robot_, q, open, frames_now_);
  forward_kinematics(robot_, q_next, open, frames_next_);
  for (const auto& [c, k] : mocap_) {
    const Isometry3d& X = frames_now_.X_WL[c];
    const Quaterniond r(X.linear());
    for (int i = 0; i < 3; ++i)
      d_->mocap_pos[3 * k + i] = X.translation()[i];
    d_->mocap_quat[4 * k] = r.w();
    d_->mocap_quat[4 * k + 1] = r.x();
    d_->mocap_quat[4 * k + 2] = r.y();
    d_->mocap_quat[4 * k + 3] = r.z();
  }
  const Isometry3d& X0 = frames_now_.X_WL[robot_.hand_index];
  const Isometry3d& X1 = frames_next_.X_WL[robot_.hand_index];
  const Quaterniond r0(X0.linear());
  const Eigen::AngleAxisd turn(X0.linear().transpose() * X1.linear());
  const Vector3d w_H = turn.angle() * turn.axis() / m_->opt.timestep;  // in the hand frame
  const Vector3d v_W = (X1.translation() - X0.translation()) / m_->opt.timestep;
  mjtNum* qpos = d_->qpos + hand_qpos_;
  mjtNum* qvel = d_->qvel + hand_dof_;
  for (int i = 0; i < 3; ++i) {
    qpos[i] = X0.translation()[i];
    qvel[i] = v_W[i];
    qvel[3 + i] = w_H[i];
  }
  qpos[3] = r0.w();
  qpos[4] = r0.x();
  qpos[5] = r0.y();
  qpos[6] = r0.z();
}

// One step: the arm along its path, the jaws towards their goal at their speed.
void Simulation::step(const Joints& q, const Joints& q_next, int waypoint) {
  drive_arm(q, q_next);
  const double dj = 0.5 * robot_.max_opening / kJawCloseTime * m_->opt.timestep;
  jaw_target_ = jaw_goal_ < jaw_target_ ? std::max(jaw_goal_, jaw_target_ - dj)
                                        : std::min(jaw_goal_, jaw_target_ + dj);
  for (int a : actuator_)
    d_->ctrl[a] = jaw_target_;
  const double t = d_->time;
  mj_step(m_, d_);
  // MuJoCo resets a simulation whose accelerations blew up and carries on
  // from time 0: a result after that would be of another run.
  if (d_->warning[mjWARN_BADQACC].number > 0)
    throw std::runtime_error("MuJoCo's simulation diverged at t = " + std::to_string(t) +
                             " s (" + t_mujoco_warning +
                             "): the physical check cannot be trusted");
  ++result_.steps;
  q_ = q_next;
  track_overlap();
  // After GC, a part both jaws have stopped on is held (also when they reach
  // it only after GC's time, as the arm moves on).
  if (closing_ && held_ < 0) {
    stalled_ = std::abs(d_->qvel[jaw_dof_]) < kStallSpeed ? stalled_ + m_->opt.timestep : 0;
    if (stalled_ >= kStallTime)
      take_hold(grasped_object());
  }
  if (held_ >= 0)
    watch_hold(waypoint);
}

// The scene object whose body is `body`, or -1 (the table, the robot).
int Simulation::scene_object(int body) const {
  const auto it = std::find(object_body_.begin(), object_body_.end(), body);
  return it == object_body_.end() ? -1 : static_cast<int>(it - object_body_.begin());
}

// The overlap of a contact's two bodies [m]. Between two parts, or a part and
// the table, it is measured on the replay's exact shapes (world/collision_depth)
// where MuJoCo has put them, as the replay would measure it: MuJoCo's own
// `dist` is its collider's estimate, and its box-box collider reports phantom
// contacts as deep as a box's width for boxes resting face to face
// (google-deepmind/mujoco#3476; seen here: 15 mm for a box set on a box that
// rests on it). With the robot, MuJoCo's `dist`.
double Simulation::overlap_depth(const mjContact& c) {
  const int o1 = scene_object(m_->geom_bodyid[c.geom1]);
  const int o2 = scene_object(m_->geom_bodyid[c.geom2]);
  const bool table1 = m_->geom_bodyid[c.geom1] == 0, table2 = m_->geom_bodyid[c.geom2] == 0;
  if ((o1 < 0 && !table1) || (o2 < 0 && !table2) || (o1 < 0 && o2 < 0))
    return -c.dist;
  for (int o : {o1, o2})
    if (o >= 0)
      world_.set_pose(world_.object_body(o), body_pose(object_body_[o]));
  if (o1 < 0 || o2 < 0)
    return std::max(0.0, -world_.table_clearance(world_.object_body(o1 < 0 ? o2 : o1)));
  return world_.penetration(world_.object_body(o1), world_.object_body(o2));
}

// The deepest overlap of the step, unless it is the hand's or a jaw's with a movable part.
void Simulation::track_overlap() {
  const auto gripping = [&](int b) {
    return b == hand_body_ || b == jaw_body_[0] || b == jaw_body_[1];
  };
  const auto movable = [&](int b) {
    const int o = scene_object(b);
    return o >= 0 && scene_.objects[o].movable;
  };
  const auto name = [&](int b) -> std::string {
    const char* n = b == 0 ? nullptr : mj_id2name(m_, mjOBJ_BODY, b);
    return n ? n : "table";
  };
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    // Measured where MuJoCo's own estimate passes the deepest so far or
    // kMeasuredOverlap (the estimate is not a bound: 0.56 mm where the shapes
    // overlapped 1.1 mm, seen once), as measuring every resting contact of
    // every step would cost more than the step.
    if (-c.dist <= std::min(result_.deepest_overlap.depth, kMeasuredOverlap))
      continue;
    const int b1 = m_->geom_bodyid[c.geom1], b2 = m_->geom_bodyid[c.geom2];
    if ((gripping(b1) && movable(b2)) || (gripping(b2) && movable(b1)))
      continue;
    const double depth = overlap_depth(c);
    if (depth > result_.deepest_overlap.depth)
      result_.deepest_overlap = {depth, {name(b1), name(b2)}, d_->time};
  }
}

// The steps that bring the simulated time to the end of an item taking
// `duration` [s] on the unit's clock (the items' unit times added up), so
// that the run lasts what the unit takes whatever the timestep.
int Simulation::steps_for(double duration) {
  unit_time_ += duration;
  const long end = std::lround(unit_time_ / m_->opt.timestep);
  return static_cast<int>(std::max(0L, end - result_.steps));
}

// A move: the arm along the one motion rule (program/segment.hpp) at the
// unit's profile in the unit's time (unit_move_fraction). A straight segment the arm
// cannot follow is verification's unreachable problem: the arm stops at
// the last configuration it reaches, and the unit, in error mode, runs no
// more of the program.
bool Simulation::run_move(const ScheduleItem& item) {
  const int n = steps_for(item.duration);
  const MotionSegment segment(robot_, item.q0, item.q1, item.motion);
  Joints q = q_;
  for (int k = 1; k <= n; ++k) {
    const IkResult ik = segment.at(unit_move_fraction(item.duration * k / n, item.duration));
    if (!ik.ok()) {
      result_.problems.push_back({ProblemKind::Unreachable,
                                  d_->time,
                                  item.waypoint,
                                  {},
                                  ik.excess(),
                                  "straight line leaves the reach: " + ik.message(robot_)});
      return false;
    }
    step(q, ik.q, item.waypoint);
    q = ik.q;
  }
  // A move shorter than a step ends where the next step starts from.
  q_ = item.q1;
  return true;
}

// GC: the jaws close at their speed with GP's starting force for its time,
// then its holding force; the arm waits for the unit's time of GC and its TI.
// What both jaws touch is held (now, or when the jaws reach it later).
void Simulation::run_close(const ScheduleItem& item) {
  const double dt = m_->opt.timestep;
  const GripForce& gp = item.grip;
  grip_ = gp;
  jaw_goal_ = -0.5 * robot_.max_opening;
  jaw_target_ = d_->qpos[jaw_qpos_];
  closing_ = true;
  stalled_ = 0;
  held_ = -1;
  set_force(gp.start_level);
  const int n = steps_for(item.duration);
  for (int k = 0; k < n; ++k) {
    if (k * dt >= gp.start_time)
      set_force(gp.retain_level);
    step(q_, q_, item.waypoint);
  }
  set_force(gp.retain_level);
}

// Holds `object` (-1: none) from now: where it is in the hand is where it stays.
void Simulation::take_hold(int object) {
  held_ = object;
  slip_problem_ = -1;
  if (held_ < 0)
    return;
  // Grasped again: an earlier release of it is no longer watched.
  std::erase_if(released_, [&](const Released& r) { return r.object == held_; });
  const Isometry3d X_WH = body_pose(hand_body_);
  const int b = object_body_[held_];
  X_HO_ = X_WH.inverse() * body_pose(b);
  p_HC_ = X_WH.inverse() * centre_of_mass(b);
}

// GO: the jaws open (fully, at their speed) and the held part is let go;
// the unit takes GO's time before it moves on.
void Simulation::run_open(const ScheduleItem& item) {
  jaw_goal_ = 0;
  jaw_target_ = d_->qpos[jaw_qpos_];  // the jaws start opening from where they stopped
  closing_ = false;
  set_force(grip_.start_level);
  const int part = held_;
  held_ = -1;
  Released r;
  if (part >= 0) {
    r.object = part;
    r.waypoint = item.waypoint;
    r.t = d_->time;
    r.R_WO = body_pose(object_body_[part]).linear();
    r.p_WC = centre_of_mass(object_body_[part]);
  }
  const int n = steps_for(item.duration);
  for (int k = 0; k < n; ++k)
    step(q_, q_, item.waypoint);
  if (part < 0)
    return;
  r.support = contacts_of(object_body_[part]);
  released_.push_back(r);
}

// The object whose geoms touch both jaws, or -1.
int Simulation::grasped_object() const {
  for (size_t o = 0; o < object_body_.size(); ++o) {
    if (!scene_.objects[o].movable)
      continue;
    const std::vector<int> touching = contacts_of(object_body_[o]);
    const auto has = [&](int b) {
      return std::find(touching.begin(), touching.end(), b) != touching.end();
    };
    if (has(jaw_body_[0]) && has(jaw_body_[1]))
      return static_cast<int>(o);
  }
  return -1;
}

// The bodies (0 = the world: table and fixtures) in contact with `body`.
std::vector<int> Simulation::contacts_of(int body) const {
  std::vector<int> out;
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    const int b1 = m_->geom_bodyid[c.geom1], b2 = m_->geom_bodyid[c.geom2];
    const int other = b1 == body ? b2 : b2 == body ? b1 : -1;
    if (other >= 0 && std::find(out.begin(), out.end(), other) == out.end())
      out.push_back(other);
  }
  return out;
}

Isometry3d Simulation::body_pose(int body) const {
  Isometry3d X = Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    X.translation()[r] = d_->xpos[3 * body + r];
    for (int c = 0; c < 3; ++c)
      X.linear()(r, c) = d_->xmat[9 * body + 3 * r + c];
  }
  return X;
}

Vector3d Simulation::centre_of_mass(int body) const {
  return Vector3d(d_->xipos[3 * body], d_->xipos[3 * body + 1], d_->xipos[3 * body + 2]);
}

// Slipping: the held part's frame origin or centre of mass moved in the hand.
void Simulation::watch_hold(int waypoint) {
  const int b = object_body_[held_];
  const Isometry3d X_WH = body_pose(hand_body_);
  const Isometry3d X_HO = X_WH.inverse() * body_pose(b);
  const Vector3d p_HC =
      X_WH.inverse() * Vector3d(d_->xipos[3 * b], d_->xipos[3 * b + 1], d_->xipos[3 * b + 2]);
  const double moved =
      std::max((X_HO.translation() - X_HO_.translation()).norm(), (p_HC - p_HC_).norm());
  if (moved <= options_.slip_tolerance)
    return;
  const std::string& name = scene_.objects[held_].name;
  if (slip_problem_ < 0) {
    slip_problem_ = static_cast<int>(result_.problems.size());
    result_.problems.push_back({ProblemKind::Slipped, d_->time, waypoint, {name}, moved, ""});
  }
  Problem& p = result_.problems[slip_problem_];
  p.value = std::max(p.value, moved);
  p.message = name + " slipped in the jaws by up to " + mm(p.value);
}

// Tipped: a released part turned more than the limit, or left what it rested on.
void Simulation::check_releases() {
  for (const Released& r : released_) {
    const int b = object_body_[r.object];
    const double turned = turned_angle(scene_.objects[r.object], r.R_WO, body_pose(b).linear());
    const std::vector<int> now = contacts_of(b);
    bool left = false;
    for (int s : r.support)
      if (std::find(now.begin(), now.end(), s) == now.end() && s != jaw_body_[0] &&
          s != jaw_body_[1] && s != hand_body_)
        left = true;
    if (turned <= options_.tip_angle && !left)
      continue;
    char buf[200];
    std::snprintf(buf, sizeof buf, "%s tipped after its release: turned %.2f deg%s",
                  scene_.objects[r.object].name.c_str(), rad_to_deg(turned),
                  left ? ", left its support" : "");
    result_.problems.push_back(
        {ProblemKind::Tipped, r.t, r.waypoint, {scene_.objects[r.object].name}, turned, buf});
  }
}

// Displaced: a released part at rest farther from where it was let go,
// horizontally, than the tolerance (it rolled or slid away from its support,
// whichever body that support is).
void Simulation::check_displacements() {
  for (const Released& r : released_) {
    const Vector3d moved = centre_of_mass(object_body_[r.object]) - r.p_WC;
    const double distance = moved.head<2>().norm();
    if (distance <= options_.displacement_tolerance)
      continue;
    const std::string& name = scene_.objects[r.object].name;
    result_.problems.push_back(
        {ProblemKind::Displaced,
         r.t,
         r.waypoint,
         {name},
         distance,
         name + " came to rest " + mm(distance) + " (horizontally) from where it was let go"});
  }
}

// Unstable: a part still moving at the end.
void Simulation::check_motion() {
  const int last = static_cast<int>(program_.waypoints.size()) - 1;
  for (size_t o = 0; o < scene_.objects.size(); ++o) {
    ObjectEnd& e = result_.objects[o];
    if (!scene_.objects[o].movable || static_cast<int>(o) == held_)
      continue;
    if (e.speed <= options_.unstable_speed && e.angular_speed <= options_.unstable_angular_speed)
      continue;
    char buf[200];
    std::snprintf(buf, sizeof buf, "%s still moves %.1f s after the program: %.2f mm/s, %.2f deg/s",
                  e.name.c_str(), options_.settle_time, m_to_mm(e.speed),
                  rad_to_deg(e.angular_speed));
    result_.problems.push_back({ProblemKind::Unstable, d_->time, last, {e.name}, e.speed, buf});
  }
}

// Jammed: a part in a hole (within its radius of the axis) resting more than
// the tolerance above the hole's bottom.
void Simulation::check_jams(const CollisionWorld& world) {
  const int last = static_cast<int>(program_.waypoints.size()) - 1;
  for (const Goal& g : scene_.goals) {
    if (g.type != GoalType::Inside)
      continue;
    const int oi = scene_.find(g.object), hi = scene_.find(g.hole);
    const SceneObject& h = scene_.objects[hi];
    const Isometry3d& X_WH = world.pose(world.object_body(hi));
    const Vector3d axis = X_WH.linear().col(2);
    const Vector3d floor = X_WH * h.hole_floor_O();
    const Vector3d r = world.pose(world.object_body(oi)).translation() - floor;
    const double above = r.dot(axis), off_axis = (r - above * axis).norm();
    if (off_axis > h.hole_radius || above <= options_.jam_tolerance || above > h.hole_depth)
      continue;
    result_.problems.push_back(
        {ProblemKind::Jammed,
         d_->time,
         last,
         {g.object, g.hole},
         above,
         g.object + " jammed in " + g.hole + " " + mm(above) + " above the hole's bottom"});
  }
}

// The end state: poses, heights, speeds; the checks on it; the goals.
void Simulation::finish(const Cell& start) {
  Cell cell = start;
  for (size_t o = 0; o < scene_.objects.size(); ++o) {
    const int b = object_body_[o];
    ObjectEnd e;
    e.name = scene_.objects[o].name;
    e.X_WO = body_pose(b);
    mjtNum v[6];
    mj_objectVelocity(m_, d_, mjOBJ_BODY, b, v, 0);
    e.angular_speed = Vector3d(v[0], v[1], v[2]).norm();
    e.speed = Vector3d(v[3], v[4], v[5]).norm();
    cell.world.set_pose(cell.world.object_body(static_cast<int>(o)), e.X_WO);
    e.bottom_height = cell.world.table_clearance(cell.world.object_body(static_cast<int>(o)));
    result_.objects.push_back(e);
  }
  check_releases();
  check_displacements();
  check_motion();
  check_jams(cell.world);
  result_.goals = check_goals(physical_goals(scene_), cell.world, options_.resting_tolerance);
}

PhysicsResult Simulation::run() {
  const auto wall0 = std::chrono::steady_clock::now();
  q_ = scene_.initial_joints;
  mj_forward(m_, d_);
  const double dt = m_->opt.timestep;
  for (const ScheduleItem& item :
       build_schedule(program_, robot_, q_, options_.unit_speed, options_.grip_dwell)) {
    if (item.kind == ScheduleItem::Kind::Move) {
      if (!run_move(item))
        break;
    } else if (item.kind == ScheduleItem::Kind::Close)
      run_close(item);
    else
      run_open(item);
  }
  result_.program_end = d_->time;
  const int last = static_cast<int>(program_.waypoints.size()) - 1;
  const int settle = static_cast<int>(std::ceil(options_.settle_time / dt));
  for (int k = 0; k < settle; ++k)
    step(q_, q_, last);
  // MuJoCo drops contacts beyond its buffers: a result without them is wrong.
  if (d_->warning[mjWARN_CONTACTFULL].number > 0 || d_->warning[mjWARN_CNSTRFULL].number > 0)
    throw std::runtime_error("MuJoCo ran out of contact buffers (" + std::to_string(m_->nconmax) +
                             " contacts, " + std::to_string(m_->njmax) +
                             " constraint rows): too many parts touching at once");
  finish(Cell(robot_, scene_));
  result_.engine_version = mj_version();
  result_.timestep = dt;
  result_.simulated = d_->time;
  result_.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return result_;
}

}  // namespace

double grip_force_at(const RobotModel& robot, int level) {
  return std::clamp(level, 0, kGripTopLevel) * (robot.grip_force / kGripTopLevel);
}

bool PhysicsResult::ok() const {
  if (!problems.empty())
    return false;
  return std::all_of(goals.begin(), goals.end(), [](const GoalResult& g) { return g.met; });
}

const ObjectEnd& PhysicsResult::object(const std::string& name) const {
  for (const ObjectEnd& e : objects)
    if (e.name == name)
      return e;
  throw InputError(InputLocation("physics result", 0, "object"),
                   "no object called \"" + name + "\"");
}

PhysicsResult simulate(const Program& program, const Scene& scene, const RobotModel& robot,
                       const PhysicsOptions& options) {
  Simulation sim(program, scene, robot, options);
  return sim.run();
}

PhysicsResult simulate(const Task& task, const PhysicsOptions& options) {
  return simulate(task.program, task_scene(task, task.program.source), task.robot, options);
}

std::string build_mjcf(const Scene& scene, const RobotModel& robot, const PhysicsOptions& options) {
  return write_mjcf(scene, robot, options);
}

}  // namespace vdt::physics
