#pragma once
/// The direct-teaching session (paper section 3): once per hand-sensor sample,
/// pose the operator's hand, bind the robot's hand to it on a grasping
/// gesture, turn the bound palm's motion into a goal for the tool centre
/// point, project it to the five axes, solve the inverse kinematics, keep the
/// arm and what it holds out of the objects (cut back to first contact, then
/// slide along the touched faces), run the gripper, and record.
///
/// Teaching refuses what verification refuses: every recorded motion is
/// checked as sim/motion.hpp replays it (the steps verification checks), and
/// the gripper follows sim/gripper.hpp: GC closes at once until the fingers
/// touch, and GO, which opens the fingers fully, is refused while a finger
/// would strike something. What verification would still report (a dropped
/// or floating part, an unmet goal) is the session's problems().
///
/// A motion from one waypoint to the next with the held part on the same
/// hole's auxiliary line at both (the constraint's Constrained mode) is
/// recorded as a straight line (Motion::Straight, drive unit MS), so that the
/// replay, the physical simulation and the real arm slide the part along the
/// axis instead of swinging it off the axis by joint interpolation; every
/// other motion is joint-interpolated (MO).

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vdt/core/units.hpp"
#include "vdt/hand/gesture.hpp"
#include "vdt/hand/hand_model.hpp"
#include "vdt/hand/one_euro.hpp"
#include "vdt/program/program.hpp"
#include "vdt/sim/cell.hpp"
#include "vdt/sim/checks.hpp"
#include "vdt/sim/gripper.hpp"
#include "vdt/sim/motion.hpp"
#include "vdt/teach/aux_lines.hpp"
#include "vdt/world/collision.hpp"

namespace vdt {

/// Settings of a teaching session.
struct TeachOptions {
  hand::GestureParams gesture;           ///< grasp / open thresholds on the mean flex
  bool filter = false;                   ///< One Euro filter on the palm pose
  hand::PoseFilterParams filter_params;  ///< its parameters
  double grip_speed = 0;                 ///< the fingers are shown moving at [m/s]; 0: the robot's finger_speed
  double dropout_hold = 0.5;             ///< keep the binding this long through a dropout [s]
  bool contacts = true;                  ///< contact constraints; off: parts may pass through
  double contact_resolution = 1e-6;      ///< how close to first contact a cut motion stops [m]
  AuxLineOptions aux;                    ///< auxiliary-line constraints (paper section 3.5)
  MotionOptions motion;                  ///< the replay's steps, as verification checks them
  double penetration_tolerance = kPenetrationTolerance;  ///< as verification's [m]
  double drop_tolerance = kDropTolerance;                ///< as verification's [m]
  double resting_tolerance = kRestingTolerance;          ///< as verification's [m]
  int max_events = 1000;                                 ///< events kept; the rest are counted
  GripForce grip;  ///< the force GP sets, recorded on each close (default GP 10, 6, 3)
  /// A gap between two valid samples longer than this restarts the filter, so
  /// that a stalled live stream does not drag the palm on its return [s]
  /// (vdt-hand-stream rule, docs/hand.md).
  double filter_reset_gap = 0.25;
};

/// Why a sample's goal (or a gripper key) was not (fully) followed.
enum class RejectReason { None, OutOfReach, JointLimit, Contact, GripperBlocked };

/// The reason's name in summaries and the window ("out_of_reach", ...; "none").
std::string_view to_string(RejectReason reason);

/// Something that happened while teaching, for `vdt teach`'s summary.
struct TeachEvent {
  double t = 0;                      ///< when it began [s]
  double t_end = 0;                  ///< its last sample [s] (a streak's)
  std::string kind;                  ///< "rejected", "contact", "grasp", "release" or "drop"
  std::string cause;                 ///< rejected / contact: the RejectReason's name
  std::vector<std::string> objects;  ///< the parts involved
  std::string reason;                ///< one line (mm, deg): the streak's first
  int samples = 1;                   ///< samples of a rejection or contact streak
};

/// Rejections of one cause (and parts) less than this apart are one streak [s].
inline constexpr double kStreakGap = 0.25;

/// The operator's hand counts as still while its goal for the tool moves
/// slower than this from one sample to the next [m/s]: a resting hand's
/// tremor after the filter (a few tenths of a millimetre at 60 Hz), well
/// below a deliberate push (a slow teaching motion is 20 mm/s or more).
inline constexpr double kStillHandSpeed = 10e-3;
/// ... and turns slower than this [rad/s] (5 deg/s).
inline constexpr double kStillHandTurnRate = deg_to_rad(5.0);

/// Counters of a session, as in `vdt teach`'s summary.
struct TeachCounters {
  int samples = 0;
  int waypoints = 0;
  int grasps = 0;           ///< objects attached to the gripper
  int out_of_reach = 0;     ///< goals the arm cannot reach
  int joint_limit = 0;      ///< goals past a joint range
  int contact = 0;          ///< motions cut back by a contact
  /// Contacts that are rests, not rejections: the hand still and the robot
  /// staying where it was (a held part on its support, the fingers on a part).
  int rests = 0;
  int gripper_blocked = 0;  ///< GO refused: a finger would strike something
  int dropouts = 0;         ///< invalid sensor samples
  int bindings = 0;         ///< times the robot's hand was bound
  int aux_captures = 0;     ///< auxiliary-line captures
};

/// Everything a viewer shows of a session; read-only for clients (q and
/// gripper are the session's cell's, copied for them).
struct SessionState {
  double t = 0;  ///< time of the last sample [s]
  Joints q{};    ///< the robot's joints [rad]
  GripperState gripper;
  std::array<double, 2> shown_travel{0.03, 0.03};  ///< fingers as drawn, moving at grip_speed [m]
  Isometry3d X_WP = Isometry3d::Identity();        ///< operator palm (filtered when filtering)
  hand::HandPose hand;                             ///< the 19 hand parts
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
  /// The session's cells refer to its own robot and scene: not copied or moved.
  TeachSession(const TeachSession&) = delete;
  TeachSession& operator=(const TeachSession&) = delete;

  /// Steps 1-6 of the paper for one sensor sample. Samples must come in
  /// increasing time (the trace reader guarantees it).
  void step(const hand::HandSample& sample);

  const SessionState& state() const { return state_; }
  /// The first sample's time [s] (a device's clock may start anywhere); 0
  /// before any. Times shown to the user count from it.
  double start_time() const { return start_time_; }
  const TeachCounters& counters() const { return counters_; }
  const RobotModel& robot() const { return robot_; }
  const Scene& scene() const { return scene_; }
  /// The simulated cell at the session's state: the robot at state().q, its
  /// gripper and held part, the objects where they are (sim::Cell).
  const Cell& cell() const { return cell_; }
  const CollisionWorld& world() const { return cell_.world; }
  const RobotFrames& frames() const { return cell_.frames; }
  /// Current pose of object `i` [m].
  const Isometry3d& object_pose(int i) const { return cell_.object_pose(i); }
  /// The program recorded so far.
  const Program& program() const { return program_; }
  /// What happened, one entry per rejection streak, contact streak, grasp,
  /// release and drop (at most options().max_events; events_dropped() more).
  const std::vector<TeachEvent>& events() const { return events_; }
  long events_dropped() const { return events_dropped_; }
  /// The problems verification of the program so far would report, in its
  /// schema: parts dropped, collisions (only with contacts off), and at the
  /// present state the parts resting on nothing and each unmet goal.
  std::vector<Problem> problems() const;
  /// The scene's goals checked on the objects' present poses (as
  /// verification checks them on the end state).
  std::vector<GoalResult> goals() const;
  /// The closest the operator's palm box came to the robot hand's box [m]
  /// over the valid samples (0 once they touched); infinity before any.
  double nearest_hand_approach() const { return nearest_approach_; }
  /// Pairs (moving part, other) closer than `margin` [m] now, for viewers.
  std::vector<ContactPair> touching_pairs(double margin = 5e-5) const;
  const TeachOptions& options() const { return options_; }
  /// Sets the force GP sets for the closes recorded from now on.
  void set_grip_force(const GripForce& grip) { options_.grip = grip; }

  /// Called after each recorded waypoint / event (e.g. to append a journal).
  std::function<void(const Waypoint&)> on_waypoint;
  std::function<void(const GripperEvent&)> on_event;

 private:
  void bind_or_unbind();
  Isometry3d constrain_goal(const Isometry3d& X_WT_operator);
  void follow_goal(const Isometry3d& X_WT_goal);
  void slide_along_contact(const Isometry3d& target);
  bool slide_pose(const Isometry3d& contact_pose, const Isometry3d& target, const Vector3d& normal,
                  Joints& q_slid);
  bool try_pose(const Isometry3d& X_WT, Joints& q_out, RejectReason& reason);
  bool configuration_free(const Joints& q);
  bool motion_free(const Joints& q_to);
  Motion next_motion() const;
  void move_to(const Joints& q);
  void apply(const Joints& q);
  void run_gripper(double dt, const hand::HandSample& sample);
  void close_gripper_now();
  void open_gripper_now();
  void animate_fingers(double dt);
  void record_waypoint();
  void record_event(GripperAction action, const std::string& object);
  void note(const std::string& kind, std::vector<std::string> objects, const std::string& reason,
            const std::string& cause = "");
  void note_reject(RejectReason reason, std::vector<std::string> objects,
                   const std::string& message);

  RobotModel robot_;
  Scene scene_;
  TeachOptions options_;
  hand::HandModel hand_model_;
  hand::GestureRecognizer gesture_;
  hand::PoseFilter filter_;
  // The cell at the session's state (posed only by apply and the gripper),
  // and a copy of it that tries configurations, motions and GO.
  Cell cell_;
  Cell probe_;
  AuxLineConstraint aux_;
  SessionState state_;
  TeachCounters counters_;
  Program program_;
  std::vector<Isometry3d> object_poses_;  // scratch for the aux constraint
  std::vector<TeachEvent> events_;
  long events_dropped_ = 0;
  long streak_event_ = -1;         // the last streak's entry in events_, or -1
  // The operator's goal for the tool at the last bound sample, to tell a still
  // hand (a contact then is a rest); unset after unbinding.
  std::optional<Isometry3d> last_goal_;
  double last_goal_t_ = 0;         // its sample's time [s]
  ContactPair last_pair_;          // the pair of the last collision found
  std::vector<Problem> problems_;  // drops and (contacts off) collisions
  CollisionTracker collisions_;    // with contacts off
  double nearest_approach_ = std::numeric_limits<double>::infinity();
  double last_valid_t_ = 0;
  double start_time_ = 0;
  bool started_ = false;
  // The hole whose axis the held part was on at the last waypoint, or -1.
  int on_axis_hole_ = -1;
};

}  // namespace vdt
