#pragma once
/// Internal: the JSON form of waypoints and events shared by the program file
/// (program_io.cpp) and the teaching journal (journal.cpp). Not part of the
/// public surface; files are in mm, degrees and seconds.

#include <string>
#include <string_view>

#include "vdt/core/json_reader.hpp"
#include "vdt/program/program.hpp"

namespace vdt::internal {

/// Decimals written for each quantity: enough that a value read back converts
/// to the same rounded number (save -> load -> save is byte-identical) and
/// joints survive to well under 1e-12 rad.
inline constexpr int kTimeDecimals = 9;    ///< seconds: 1 ns
inline constexpr int kLengthDecimals = 9;  ///< millimetres: 1e-12 m
inline constexpr int kAngleDecimals = 12;  ///< degrees: 1.7e-14 rad

/// Largest allowed distance between a waypoint's tcp and the FK of its joints [m].
inline constexpr double kTcpTolerance = 1e-5;
/// Largest allowed difference of its pitch / roll from J2+J3+J4 / J5, and of
/// its orientation from the joints' [rad].
inline constexpr double kTcpAngleTolerance = 1e-6;
/// Decimals of a quaternion's components: 1e-12.
inline constexpr int kQuaternionDecimals = 12;
/// How far from 1 a quaternion's norm may be as read (its 12 decimals give 1e-12).
inline constexpr double kQuaternionNormTolerance = 1e-6;

/// Converts joints read from a version-1 program or journal, whose J1 turned
/// counter-clockwise seen from above, to today's sense (J1 negated; the
/// tool pose is unchanged).
void convert_v1_joints(Joints& q);

/// `value` rounded to `decimals` decimal places, with -0 turned into 0.
double round_decimals(double value, int decimals);

/// Appends `value` rounded to `decimals` in its shortest round-trip form.
void append_number(std::string& out, double value, int decimals);
/// Appends `text` as a JSON string literal.
void append_json_string(std::string& out, std::string_view text);

/// Appends a waypoint / an event as one compact JSON object (mm, deg, s).
/// `prismatic` says per joint which are written in mm (Program::joint_prismatic).
void append_waypoint_json(std::string& out, const Waypoint& waypoint,
                          const std::vector<bool>& prismatic = {});
void append_event_json(std::string& out, const GripperEvent& event);

/// Reads a waypoint / an event object strictly; `where` names the object.
Waypoint parse_waypoint(const Json& value, const InputLocation& where);
GripperEvent parse_event(const Json& value, const InputLocation& where);

/// Reads a close event's "grip" object {start, retain: levels 0..15, time: 0..9.9 s}.
GripForce parse_grip_force(const JsonReader& grip);

/// Completes a waypoint as parse_waypoint read it from a file of `version`
/// once the robot is known: its joint count checked, its joints converted
/// from degrees (millimetres for a prismatic joint) and from version 1's J1,
/// the quaternion of an older file computed from the joints, and its tcp
/// checked (check_waypoint_tcp). Throws InputError at `where`.
void finish_waypoint(Waypoint& waypoint, int version, const RobotModel& model,
                     const InputLocation& where);
/// Throws at `where` when the waypoint's tcp disagrees with the FK of its joints.
void check_waypoint_tcp(const Waypoint& waypoint, const RobotModel& model,
                        const InputLocation& where);

/// Writes a JSON object with one top-level field per line and the elements of
/// its array fields one per line (compact), ending in a newline.
std::string layout_document(const nlohmann::ordered_json& document);

/// The "units" object every vdt program / journal header carries.
std::string units_json();
/// Checks a header's "units" object: mm, deg, s.
void check_program_units(const JsonReader& header);

/// Reads the "robot" object into the program's robot fields.
void parse_robot_header(const JsonReader& header, Program& program);
/// Reads "scene": an object (kept as-is) or null.
void parse_scene(const JsonReader& header, Program& program);
/// Loads the robot description the program names, with its tool length;
/// failures are reported at `where` field "robot.name".
RobotModel load_program_robot(const Program& program, const InputLocation& where);
/// Gives a program read from a file what its arm's description times it by
/// (Program::joint_prismatic, joint_speed, open_time); nothing for the RV-M1.
void set_program_arm_timing(Program& program, const RobotModel& model);

/// Reads a program from `text` as load_program reads a file: streamed, each
/// waypoint and event turned into its compact form as it is parsed, with
/// every check of program_from_json. `file_name` names it in messages.
Program parse_program_text(const std::string& text, const std::string& file_name);

}  // namespace vdt::internal
