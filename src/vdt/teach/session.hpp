#pragma once
/// The direct-teaching session (paper section 3): once per hand-sensor sample,
/// pose the operator's hand, bind the robot's hand to it on a grasping
/// gesture, turn the bound palm's motion into a goal for the tool centre
/// point, project it to the five axes, solve the inverse kinematics, keep the
/// arm and what it holds out of the objects (cut back to first contact, then
/// slide along the touched faces), run the gripper, and record.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vdt/hand/gesture.hpp"
#include "vdt/hand/hand_model.hpp"
#include "vdt/hand/one_euro.hpp"
#include "vdt/program/program.hpp"
#include "vdt/teach/aux_lines.hpp"
#include "vdt/teach/gripper.hpp"
#include "vdt/world/collision.hpp"

namespace vdt {

/// Settings of a teaching session.
struct TeachOptions {
  hand::GestureParams gesture;           ///< grasp / open thresholds on the mean flex
  bool filter = false;                   ///< One Euro filter on the palm pose
  hand::PoseFilterParams filter_params;  ///< its parameters
  double grip_speed = 0.040;             ///< closing and opening speed of the gripper [m/s]
  double dropout_hold = 0.5;             ///< keep the binding this long through a dropout [s]
  bool contacts = true;                  ///< contact constraints; off: parts may pass through
  double contact_resolution = 1e-6;      ///< how close to first contact a cut motion stops [m]
  AuxLineOptions aux;                    ///< auxiliary-line constraints (paper section 3.5)
  /// A gap between two valid samples longer than this restarts the filter, so
  /// that a stalled live stream does not drag the palm on its return [s]
  /// (vdt-hand-stream rule, docs/hand.md).
  double filter_reset_gap = 0.25;
};

/// Why a sample's goal was not (fully) followed.
enum class RejectReason { None, OutOfReach, JointLimit, Contact };

/// Counters of a session, as in `vdt teach`'s summary.
struct TeachCounters {
  int samples = 0;
  int waypoints = 0;
  int grasps = 0;        ///< objects attached to the gripper
  int out_of_reach = 0;  ///< goals the arm cannot reach
  int joint_limit = 0;   ///< goals past a joint range
  int contact = 0;       ///< motions cut back by a contact
  int dropouts = 0;      ///< invalid sensor samples
  int bindings = 0;      ///< times the robot's hand was bound
  int aux_captures = 0;  ///< auxiliary-line captures
};

/// Everything a viewer shows of a session; read-only for clients.
struct SessionState {
  double t = 0;  ///< time of the last sample [s]
  Joints q{};    ///< the robot's joints [rad]
  GripperState gripper;
  Isometry3d X_WP = Isometry3d::Identity();  ///< operator palm (filtered when filtering)
  hand::HandPose hand;                       ///< the 19 hand parts
  hand::Gesture gesture = hand::Gesture::Open;
  bool bound = false;                        ///< the robot's hand follows the palm
  Isometry3d X_PT = Isometry3d::Identity();  ///< tool in palm, fixed at binding
  bool sensor_valid = true;
  RejectReason last_reject = RejectReason::None;
  std::string last_reject_message;  ///< e.g. the IK reason, in mm and deg
  AuxState aux;                     ///< auxiliary-line constraint
};

/// A teaching session over one scene.
class TeachSession {
 public:
  TeachSession(RobotModel robot, Scene scene, TeachOptions options = {});

  /// Steps 1-6 of the paper for one sensor sample. Samples must come in
  /// increasing time (the trace reader guarantees it).
  void step(const hand::HandSample& sample);

  const SessionState& state() const { return state_; }
  const TeachCounters& counters() const { return counters_; }
  const RobotModel& robot() const { return robot_; }
  const Scene& scene() const { return scene_; }
  const CollisionWorld& world() const { return *world_; }
  const RobotFrames& frames() const { return frames_; }
  /// Current pose of object `i` [m].
  const Isometry3d& object_pose(int i) const { return world_->pose(world_->object_body(i)); }
  /// The program recorded so far.
  const Program& program() const { return program_; }
  /// Pairs (moving part, other) closer than `margin` [m] now, for viewers.
  std::vector<ContactPair> touching_pairs(double margin = 5e-5) const;
  const TeachOptions& options() const { return options_; }

  /// Called after each recorded waypoint / event (e.g. to append a journal).
  std::function<void(const Waypoint&)> on_waypoint;
  std::function<void(const GripperEvent&)> on_event;

 private:
  void bind_or_unbind();
  void follow_goal(const Isometry3d& X_WT_goal);
  bool try_pose(const Isometry3d& X_WT, Joints& q_out, RejectReason& reason);
  bool path_free(const Isometry3d& from, const Isometry3d& to);
  bool configuration_free(const Joints& q);
  void apply(const Joints& q);
  void run_gripper(double dt, const hand::HandSample& sample);
  void release();
  void record_waypoint();
  void record_event(GripperAction action, const std::string& object);
  void pose_held_object();

  RobotModel robot_;
  Scene scene_;
  TeachOptions options_;
  hand::HandModel hand_model_;
  hand::GestureRecognizer gesture_;
  hand::PoseFilter filter_;
  std::unique_ptr<CollisionWorld> world_;
  std::unique_ptr<RobotCollisionRules> rules_;
  AuxLineConstraint aux_;
  RobotFrames frames_;
  SessionState state_;
  TeachCounters counters_;
  Program program_;
  std::vector<Isometry3d> object_poses_;  // scratch for the aux constraint
  double last_valid_t_ = 0;
  bool started_ = false;
};

}  // namespace vdt
