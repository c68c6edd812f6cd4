#pragma once
/// Physical verification (issue 15): a task simulated on MuJoCo with weight,
/// friction and the RV-M1's coupled parallel jaws. The arm follows the
/// program's replayed joint trajectory (sim/motion.hpp) at the drive unit's
/// speeds, kinematically; the jaws close with the force GP sets; movable parts
/// are free bodies under gravity, with the scene's masses and friction (an
/// object's `mass` or `density`, `friction`, the table's friction). A mesh
/// object collides by its convex hull in MuJoCo (its exact triangles in the
/// replay's checks); its mass and inertia come from its triangles. Time is the simulation's own
/// (the unit's timing of the program: simulated time is unit_program_duration
/// plus the settling), never the wall clock, so a run repeats bit for bit.
///
/// Problems found (sim's vocabulary): `slipped` (a held part moves more than
/// 1 mm relative to the jaws), `tipped` (a released part turns more than 5 deg
/// or leaves its support), `unstable` (a part still moves 2 s after the
/// program ends), `jammed` (an insertion stops more than 1 mm short of the
/// hole's bottom), `displaced` (a released part comes to rest more than 5 mm,
/// horizontally, from where it was let go); the scene's goals are judged on
/// the physical end state.

#include <string>
#include <vector>

#include "vdt/program/timing.hpp"
#include "vdt/sim/checks.hpp"
#include "vdt/sim/task.hpp"

namespace vdt::physics {

/// Coulomb friction of the jaws' pads and the arm's links: 0.5, as a scene
/// object's default (issue 15); a contact takes the larger of its two bodies'.
inline constexpr double kRobotFriction = 0.5;
/// Simulation step [s]: 2 ms (the step of the reference drop test in
/// shared/reference/devices-and-engines.md).
inline constexpr double kTimestep = 0.002;
/// A held part moving further than this relative to the jaws slipped [m]: 1 mm.
inline constexpr double kSlipTolerance = 0.001;
/// A released part turning more than this tipped [rad]: 5 deg.
inline constexpr double kTipAngle = 5.0 * 3.14159265358979323846 / 180.0;
/// How long the cell is simulated after the program's end before the
/// `unstable` check [s]: 2 s.
inline constexpr double kSettleTime = 2.0;
/// A part faster than this at the end is still moving [m/s]: 2 mm/s.
inline constexpr double kUnstableSpeed = 0.002;
/// A part turning faster than this at the end is still moving [rad/s]: 2 deg/s.
inline constexpr double kUnstableAngularSpeed = 2.0 * 3.14159265358979323846 / 180.0;
/// An insertion ending further than this above the hole's bottom jammed [m]: 1 mm.
inline constexpr double kJamTolerance = 0.001;
/// Resting, for goals on the physical state [m]: 0.5 mm, as soft contacts
/// sink by a fraction of a millimetre under load.
inline constexpr double kPhysicsRestingTolerance = 0.0005;

/// GP's firmest force level (shared/reference/rv-m1.md: GP s, h, t with
/// levels 0..15).
inline constexpr int kGripTopLevel = 15;

/// Each jaw's force [N] at GP level `level` (clamped to 0..15): the arm's
/// force at level 15 (RobotModel::grip_force, from its description: 11.77 N
/// for the RV-M1, an assumption written down in data/robots/rv-m1.json) scaled
/// linearly. Each close uses the GP its event recorded (GripperEvent::grip).
double grip_force_at(const RobotModel& robot, int level);

/// Settings of a physical run.
struct PhysicsOptions {
  double timestep = kTimestep;  ///< simulation step [s]
  int unit_speed = 5;           ///< SP level 0..9 the arm moves at (as vdt verify --speed)
  double grip_dwell = kUnitGripDwell;  ///< the TI after each GC and GO [s] (as vdt export's)
  double settle_time = kSettleTime;                       ///< after the program [s]
  double slip_tolerance = kSlipTolerance;                 ///< [m]
  double tip_angle = kTipAngle;                           ///< [rad]
  double unstable_speed = kUnstableSpeed;                 ///< [m/s]
  double unstable_angular_speed = kUnstableAngularSpeed;  ///< [rad/s]
  double jam_tolerance = kJamTolerance;                   ///< [m]
  double displacement_tolerance = kDisplacementTolerance;  ///< horizontal, after a release [m]
  double resting_tolerance = kPhysicsRestingTolerance;    ///< for goals [m]
};

/// One object at the end of the run.
struct ObjectEnd {
  std::string name;
  Isometry3d X_WO = Isometry3d::Identity();  ///< pose of its frame O (bottom centre) [m]
  double bottom_height = 0;                  ///< height of its lowest point above the table [m]
  double speed = 0;                          ///< linear speed of its centre of mass [m/s]
  double angular_speed = 0;                  ///< [rad/s]
};

/// The deepest overlap of two bodies in MuJoCo's contacts over a run, the
/// jaws' and the hand's own hold on a part aside (its pads press into what
/// they grip): for cross-checking the replay's collisions (issue 24).
struct PhysicalOverlap {
  /// Penetration [m]; 0 when none. Between two parts or a part and the
  /// table, measured on the replay's exact shapes at MuJoCo's poses (its
  /// box-box collider reports phantom contacts, mujoco#3476); with the
  /// robot, minus MuJoCo's contact distance.
  double depth = 0;
  std::string parts[2];  ///< the two bodies: scene object or robot part names, or "table"
  double t = 0;          ///< simulated time of the deepest [s]
};

/// The outcome of a physical run.
struct PhysicsResult {
  std::vector<Problem> problems;   ///< slipped, tipped, unstable, jammed
  std::vector<GoalResult> goals;   ///< the scene's goals on the end state
  std::vector<ObjectEnd> objects;  ///< per scene object, in the scene's order
  PhysicalOverlap deepest_overlap;  ///< the deepest overlap of the run
  int engine_version = 0;          ///< mj_version(), e.g. 222 for 2.2.2
  double timestep = 0;             ///< [s]
  double simulated = 0;            ///< simulated time, program and settling [s]
  double program_end = 0;          ///< simulated time at which the program ended [s]
  double wall = 0;                 ///< wall-clock time the run took [s] (reported only)
  long steps = 0;                  ///< simulation steps taken

  /// No problem and every goal met.
  bool ok() const;
  /// The end state of the object called `name`; throws InputError when none is.
  const ObjectEnd& object(const std::string& name) const;
  /// Height of the lowest point of object `name` above the table at the end [m].
  double bottom_height(const std::string& name) const { return object(name).bottom_height; }
  /// Pose of object `name` at the end [m].
  const Isometry3d& end_pose(const std::string& name) const { return object(name).X_WO; }
};

/// Simulates `program` in `scene` with `robot` (the scene's initial state,
/// the program's moves and gripper events, then `settle_time`). Throws
/// std::runtime_error with MuJoCo's message when MuJoCo refuses the model it
/// built (a bug, not an input's fault), never for a program's outcome.
PhysicsResult simulate(const Program& program, const Scene& scene, const RobotModel& robot,
                       const PhysicsOptions& options = {});

/// The same for a loaded task; throws InputError when it has no scene.
PhysicsResult simulate(const Task& task, const PhysicsOptions& options = {});

/// The MuJoCo model (MJCF XML) that simulate() builds for `scene` and `robot`.
std::string build_mjcf(const Scene& scene, const RobotModel& robot,
                       const PhysicsOptions& options = {});

}  // namespace vdt::physics
