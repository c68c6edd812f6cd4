#pragma once
/// Where shipped data (robot descriptions, scenes) is found.

#include <string>
#include <vector>

namespace vdt {

/// The data directory: $VDT_DATA_DIR when set, else the source tree's data/.
std::string data_dir();

/// Names of the bundled robot descriptions, sorted.
std::vector<std::string> bundled_robot_names();

/// Resolves a robot description given on the command line by name ("rv-m1")
/// or by path: a value containing '/' or ending in ".json" is a path, anything
/// else a name resolved by bundled_robot_path.
std::string resolve_robot_path(const std::string& name_or_path);

/// The file of the bundled robot description `name` (data_dir()/robots/NAME.json).
/// Names found inside files (a scene's robot.model, a program's robot.name)
/// go through here only, so a file can never make vdt open a path of its
/// choosing: a name must be 1..64 of [A-Za-z0-9_-] (no '/', no '.') and name
/// a bundled description; otherwise throws InputError (no location) listing
/// the bundled names.
std::string bundled_robot_path(const std::string& name);

}  // namespace vdt
