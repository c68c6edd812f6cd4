#pragma once
/// Where shipped data (robot descriptions, scenes) is found.

#include <string>

namespace vdt {

/// The data directory: $VDT_DATA_DIR when set, else the source tree's data/.
std::string data_dir();

/// Resolves a robot description given by name ("rv-m1") or by path: a value
/// containing '/' or ending in ".json" is a path, anything else a name looked
/// up as data_dir()/robots/NAME.json.
std::string resolve_robot_path(const std::string& name_or_path);

}  // namespace vdt
