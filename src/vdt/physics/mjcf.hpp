#pragma once
/// The MJCF model of a cell (internal to physics): names of its bodies,
/// joints and actuator, and the writer. Names from scene files are escaped
/// for XML.

#include <string>
#include <string_view>

#include "vdt/physics/physics.hpp"

namespace vdt::physics::internal {

/// `text` with XML's five special characters escaped (&amp; &lt; &gt; &quot; &apos;).
std::string escape_xml(std::string_view text);

/// The body of scene object `name`.
std::string object_body_name(const std::string& name);
/// The body of robot component `name`.
std::string robot_body_name(const std::string& name);
/// The slide joints of the left and right jaws.
inline constexpr const char* kJawJoint[2] = {"robot:jaw_left", "robot:jaw_right"};
/// The hand's free joint (driven kinematically along the trajectory).
inline constexpr const char* kHandJoint = "robot:hand_free";
/// The jaws' position actuators, one a jaw, each limited to GP's force: each
/// jaw presses a held part with that force. (One actuator on one jaw, the
/// other coupled to it, would split its force between the two jaws, and
/// the coupling's softness would carry the load and shift the centre.)
inline constexpr const char* kJawActuator[2] = {"robot:jaw_left_drive", "robot:jaw_right_drive"};

/// Time [s] in which the jaws close from fully open to shut: 0.5 s
/// (assumed; no jaw speed is published). Chosen so that a close, and the
/// the 50 ms the hold takes to start (simulate.cpp), is done within the time the unit's
/// clock gives a GC with the export's TI (kUnitCloseTime + kUnitGripDwell,
/// 0.8 s at GP 10, 6, 3), and the arm never moves on with the jaws still
/// closing; the replay's 40 mm/s (sim/gripper.hpp) took 0.75 s to reach a
/// 30 mm part, and shutting in GC's 0.3 s alone (100 mm/s a jaw) knocks a
/// centred 30 mm cube 0.65 mm aside. Each jaw moves at half the opening over
/// this time: 60 mm/s for the RV-M1's 60 mm.
inline constexpr double kJawCloseTime = 0.5;
/// Position gain of the jaws' actuator [N/m]: the force saturates at GP's
/// limit once the jaw lags its target by a millimetre or two.
inline constexpr double kJawGain = 5000.0;
/// Reflected inertia of a jaw's drive [kg] and its damping [N s/m], near
/// critical for kJawGain: not published, chosen for a stable 2 ms step.
inline constexpr double kJawArmature = 0.05;
inline constexpr double kJawDamping = 30.0;
/// Mass [kg] and inertia [kg m^2] of the driven hand body: large, so contact
/// forces within one step barely move it before it is put back on its path.
inline constexpr double kHandMass = 100.0;
inline constexpr double kHandInertia = 1.0;

/// The MJCF text of the cell: the table, the arm's components (mocap bodies,
/// the hand a driven free body carrying the two coupled jaws), the objects
/// (free bodies when movable), at the scene's initial state.
std::string write_mjcf(const Scene& scene, const RobotModel& robot, const PhysicsOptions& options);

}  // namespace vdt::physics::internal
