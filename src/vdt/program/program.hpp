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
  Joints q{};                     ///< joint angles J1..J5 [rad]
  Pose5 pose;                     ///< tool pose of q (TCP [m], pitch, roll [rad]), kept for export
  double opening = 0;             ///< gripper opening [m]
  std::string held;               ///< name of the object held at this point; empty when none
  Motion motion = Motion::Joint;  ///< how the arm arrives here from the previous waypoint
};

/// What the gripper did.
enum class GripperAction {
  Close,  ///< grip_close: the fingers close until they touch (drive unit GC)
  Open,   ///< grip_open: the fingers open and release (drive unit GO)
};

/// A gripper event. It happens at waypoint `waypoint` (after the arm has
/// reached it and before it moves on), so refinement must keep that waypoint.
struct GripperEvent {
  double t = 0;      ///< time [s]
  int waypoint = 0;  ///< index into Program::waypoints
  GripperAction action = GripperAction::Close;
  std::string object;  ///< object grasped (Close) or released (Open); empty when none
};

/// A taught program with everything needed to verify it on its own.
struct Program {
  std::string robot_name;  ///< robot description name, e.g. "rv-m1"
  std::string robot_hash;  ///< content hash of the robot description file
  double tool_length = 0;  ///< flange to TCP [m]
  nlohmann::json scene;    ///< the scene, embedded in the scene file's own format (mm, deg)
  std::string source;      ///< what produced it, e.g. "vdt teach --input trace.jsonl"
  std::vector<Waypoint> waypoints;
  std::vector<GripperEvent> events;
};

}  // namespace vdt
