#pragma once
/// A taught program: what teaching records and what refinement, verification
/// and export work on. Plain data; file I/O is in program_io.hpp.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vdt/robot/kinematics.hpp"

namespace vdt {

/// How the robot moves from the previous waypoint to this one.
enum class Motion {
  Joint,     ///< joint interpolation (drive unit MO); what teaching records
  Straight,  ///< straight TCP line (drive unit MS)
};

/// One recorded robot configuration.
struct Waypoint {
  double t = 0;                   ///< time since the start of teaching [s]
  Joints q{};                     ///< joints Q1..QN [rad, or m for a prismatic joint]
  Pose5 pose;                     ///< tool pose of q (TCP [m], orientation, pitch, roll [rad]), kept for export
  double opening = 0;             ///< gripper opening [m]
  std::string held;               ///< name of the object held at this point; empty when none
  Motion motion = Motion::Joint;  ///< how the arm arrives here from the previous waypoint
};

/// What the gripper did.
enum class GripperAction {
  Close,  ///< grip_close: the fingers close until they touch (drive unit GC)
  Open,   ///< grip_open: the fingers open and release (drive unit GO)
};

/// Highest force level of GP's starting and retained force (GP s, r, t: 0..15).
inline constexpr int kMaxGripLevel = 15;
/// Longest starting-force time GP sets [s]: 9.9 s (t 0..99 in 0.1 s,
/// shared/reference/rv-m1.md).
inline constexpr double kMaxGripStartTime = 9.9;

/// The hand's force as GP sets it on the drive unit: on GC the jaws close
/// with the starting force, which acts for the starting time, then with the
/// retained force until GO. The defaults are the unit's at power-on,
/// GP 10, 6, 3 (docs/movemaster.md).
struct GripForce {
  int start_level = 10;     ///< starting force, level 0..15 (GP's s)
  int retain_level = 6;     ///< retained force, level 0..15 (GP's r)
  double start_time = 0.3;  ///< how long the starting force acts [s] (GP's t x 0.1 s)

  bool operator==(const GripForce&) const = default;
};

/// A gripper event. It happens at waypoint `waypoint` (after the arm has
/// reached it and before it moves on), so refinement must keep that waypoint.
struct GripperEvent {
  double t = 0;      ///< time [s]
  int waypoint = 0;  ///< index into Program::waypoints
  GripperAction action = GripperAction::Close;
  std::string object;  ///< object grasped (Close) or released (Open); empty when none
  GripForce grip{};    ///< Close: the force GP set for it (Open: the default, unused)
};

/// A taught program with everything needed to verify it on its own.
struct Program {
  std::string robot_name;  ///< robot description name, e.g. "rv-m1"
  std::string robot_hash;  ///< content hash of the robot description file
  double tool_length = 0;  ///< flange to TCP [m]
  std::string robot_urdf;  ///< any arm: its URDF (absolute path); empty for a bundled description
  std::string tool_link;   ///< any arm: the tool link named ("" for the URDF's default)
  std::vector<bool> joint_prismatic;  ///< per joint: prismatic (mm in files); empty: all revolute
  Joints joint_speed{};  ///< any arm: each joint's top speed [rad/s or m/s] (from its description)
  double open_time = 0;  ///< any arm: the time its gripper's opening (GO) takes [s]; 0: the RV-M1's
  nlohmann::json scene;    ///< the scene, embedded in the scene file's own format (mm, deg)
  std::string source;      ///< what produced it, e.g. "vdt teach --input trace.jsonl"
  std::vector<Waypoint> waypoints;
  std::vector<GripperEvent> events;
};

/// Sets a program's robot header (name, hash, tool length, and for any arm
/// its URDF, tool link and joint kinds) from the robot it is taught on.
void set_program_robot(Program& program, const RobotModel& robot);

/// Copies a program's robot header (set_program_robot's fields) to `to`.
void copy_program_robot(const Program& from, Program& to);

}  // namespace vdt
