#pragma once
// Scenes for tests, built as the JSON of a scene file (mm, deg): boxes on the
// table, the robot at given joints, goals.

#include <array>
#include <string>
#include <vector>

#include "vdt/core/json_reader.hpp"
#include "vdt/robot/kinematics.hpp"
#include "vdt/world/scene.hpp"

namespace vdt::test {

/// A box object: size and bottom-centre position [mm], yaw [deg].
Json box_json(const std::string& name, const Vector3d& size_mm, const Vector3d& position_mm,
              bool movable, double yaw_deg = 0);

/// A scene file's JSON with the RV-M1 at joints q0 [rad], the objects and goals.
Json scene_json(const Joints& q0, const Json& objects, const Json& goals = Json::array());

/// An "on_top_of" goal.
Json on_top_of_json(const std::string& object, const std::string& support, double tolerance_mm);

/// An open box of inner size `inner_mm` (x, y), walls `wall_mm` thick and
/// `height_mm` high on a 4 mm floor, centred at `centre_mm` (x, y): objects
/// box_floor, box_wall_w/e/s/n.
Json open_box_json(const Vector3d& centre_mm, double inner_mm, double wall_mm, double height_mm);

/// A triangle's three corners [mm], counter-clockwise seen from outside.
using Triangle_mm = std::array<Vector3d, 3>;

/// The 12 triangles of a cube of side `side_mm`, its bottom face centred on
/// the origin (as a box object's frame), facing outwards.
std::vector<Triangle_mm> cube_triangles(double side_mm);

/// Writes `triangles` as an ASCII STL file (the test fails if it cannot).
void write_stl(const std::string& path, const std::vector<Triangle_mm>& triangles);

/// A mesh object reading `file` (relative to the scene file), at its origin's
/// position [mm].
Json mesh_json(const std::string& name, const std::string& file, const Vector3d& position_mm,
               bool movable);

/// The scene parsed from its JSON.
Scene build_scene(const Json& json, const std::string& name = "test-scene");

}  // namespace vdt::test
