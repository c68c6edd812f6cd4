#pragma once
// Shared helpers of the viz tests: the default scene and its robot.

#include <string>

#include "vdt/world/scene.hpp"

namespace vdt::test {

/// The bundled default scene, scenes/pick_and_place.json.
inline std::string default_scene_path() {
  return std::string(VDT_SOURCE_DATA_DIR) + "/../scenes/pick_and_place.json";
}

}  // namespace vdt::test
