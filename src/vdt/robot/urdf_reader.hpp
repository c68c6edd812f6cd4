#pragma once
/// Reading an arm's description from its URDF (urdfdom) and the optional vdt
/// side file beside it (`ARM.vdt.json`, docs/robots.md) that gives what URDF
/// lacks. Every error is an InputError naming the file and the element or field.

#include <string>
#include <vector>

#include "vdt/robot/arm.hpp"

namespace vdt {

/// How to read a URDF.
struct UrdfOptions {
  std::string tool_link;                   ///< the tool link; empty: the side file's, else the default rule
  std::vector<std::string> package_paths;  ///< folders searched for `package://NAME/...`
};

/// Largest URDF read [bytes] (the public arms' URDFs are 10-100 KB).
inline constexpr size_t kMaxUrdfFileBytes = size_t{8} << 20;

/// Speed of a joint whose URDF gives none (velocity="0" or no <limit>) [rad/s or m/s].
inline constexpr double kDefaultAngularSpeed = 1.0;   // [rad/s], about 57 deg/s
inline constexpr double kDefaultLinearSpeed = 0.25;   // [m/s]

/// The default parallel gripper of an arm without fingers (docs/robots.md),
/// for URDF arms only: shaped after the RV-M1's hand (rv-m1.md: 60 mm
/// opening), closing at 40 mm/s. The RV-M1's own values are in its
/// description, data/robots/rv-m1.json.
inline constexpr double kDefaultGripperStroke = 0.060;  // [m]
inline constexpr double kDefaultGripperSpeed = 0.040;   // [m/s]
inline constexpr double kDefaultGripperForce = 11.8;    // [N] per finger (GP 15 on the RV-M1)
inline constexpr double kDefaultGoTime = 1.5;           // [s]

/// Whether a robot named on the command line or in a scene is a URDF (its
/// name ends in ".urdf", any case).
bool is_urdf_path(const std::string& name_or_path);

/// Reads the URDF at `path` (bounded by kMaxUrdfFileBytes) and its side file
/// `<path without .urdf>.vdt.json` when present. Throws InputError when the
/// file is not a URDF vdt can use: no movable joint or more than kMaxArmJoints
/// on the chain, a tool link that does not exist, a mesh file not found, a
/// limit that is not a range.
ArmDescription load_urdf_arm(const std::string& path, const UrdfOptions& options = {});

/// The same from text; `path` names it in messages and resolves relative
/// mesh files and the side file.
ArmDescription parse_urdf_arm(const std::string& text, const std::string& path,
                              const UrdfOptions& options = {});

/// The file a mesh URI names: `package://NAME/REST` is looked for as
/// DIR/NAME/REST for each package path, then for the URDF's folder and each of
/// its parents, then as REST beside the URDF; `file://ABS` and plain paths
/// (relative to the URDF's folder) as they are. Throws InputError at `where`
/// when no file is found.
std::string resolve_mesh_uri(const std::string& uri, const std::string& urdf_path,
                             const std::vector<std::string>& package_paths);

}  // namespace vdt
