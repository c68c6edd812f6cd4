#pragma once
// Shared helpers of the viz tests: the default scene's path, now one
// function in tests/support for every test.

#include <string>

#include "support/bundled_files.hpp"
#include "support/test_arms.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/world/scene.hpp"

namespace vdt::test {

/// The UR5 of tests/data/robots (its links STL meshes) with no objects, its
/// arm bent so that the tool can rise.
inline Scene ur5_mesh_scene() {
  const Json json = {{"format", "vdt-scene"},
                     {"version", 3},
                     {"units", {{"length", "mm"}, {"angle", "deg"}}},
                     {"robot", {{"urdf", kUr5Urdf}, {"tool_link", kUr5ToolLink},
                                {"joints", {0, -90, 90, -90, -90, 0}}}},
                     {"objects", Json::array()}};
  return parse_scene(json, test_arm_path("scene.json"));
}

}  // namespace vdt::test
