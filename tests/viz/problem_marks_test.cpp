// viz/problem_marks.hpp: the penetrating pairs of a posed cell with the
// contact region between them, the ring on a picture, and the overlay colours
// set apart from every object colour of the bundled scenes.

#include "vdt/viz/problem_marks.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "support/scene_builder.hpp"

namespace vdt::viz {
namespace {

TEST(ProblemMarks, APillarThroughTheArmIsFoundWithItsRegion) {
  const Joints q{0.0, 0.5, -1.2, -0.9, 0.0};
  const Scene bare = test::build_scene(test::scene_json(q, Json::array()));
  const RobotModel robot = load_scene_robot(bare);
  const Vector3d p_WT = tool_pose(robot, q).translation();
  Json objects = Json::array();
  objects.push_back(
      test::box_json("pillar", {40, 40, 400}, {p_WT.x() * 1000, p_WT.y() * 1000, 0}, false));
  const Scene scene = test::build_scene(test::scene_json(Joints{}, objects));
  const std::vector<Isometry3d> X_WO = {scene.objects[0].X_WO};
  const auto marks = penetrations_at(robot, scene, q, {0.01, 0.01}, X_WO, -1);
  ASSERT_FALSE(marks.empty());
  for (const ContactMark& m : marks) {
    EXPECT_TRUE(m.part_a == "pillar" || m.part_b == "pillar") << m.part_a << " " << m.part_b;
    EXPECT_GT(m.depth, kPenetrationTolerance);
    // The region lies inside the pillar's box.
    EXPECT_LT(std::abs(m.p_W.x() - p_WT.x()), 0.021);
    EXPECT_LT(std::abs(m.p_W.y() - p_WT.y()), 0.021);
  }
  // Free at the start pose of the bare scene.
  EXPECT_TRUE(penetrations_at(robot, bare, q, {0.01, 0.01}, {}, -1).empty());
}

TEST(ProblemMarks, TheRingIsDrawnAroundTheProjectedPoint) {
  render::Image image;
  image.width = 64;
  image.height = 48;
  image.rgba.assign(64 * 48 * 4, 0);
  render::Camera camera;
  camera.eye = Vector3d(0, -1, 0);
  camera.target = Vector3d::Zero();
  mark_contact(image, camera, Vector3d::Zero());
  // On the ring (radius 14, 4 wide) around the centre, not at the centre.
  const auto at = [&](int x, int y) { return image.rgba[(y * 64 + x) * 4]; };
  EXPECT_EQ(at(32 + 12, 24), 255);
  EXPECT_EQ(at(32, 24), 0);
  // Behind the camera: nothing.
  render::Image other = image;
  mark_contact(other, camera, Vector3d(0, -2, 0));
  EXPECT_EQ(other.rgba, image.rgba);
}

TEST(ProblemMarks, TheMarkStandsApartFromEveryBundledObjectColour) {
  // Each scene of scenes/: the mark against every object,
  // far enough in RGB that neither is mistaken for the other.
  constexpr double kMinDistance = 0.45;
  const std::filesystem::path scenes = std::filesystem::path(VDT_SOURCE_DATA_DIR) / ".." / "scenes";
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(scenes)) {
    if (entry.path().extension() != ".json")
      continue;
    const Scene scene = load_scene(entry.path().string());
    for (const SceneObject& o : scene.objects) {
      const render::Rgba c{static_cast<float>(o.color.x()), static_cast<float>(o.color.y()),
                           static_cast<float>(o.color.z()), 1.0f};
      EXPECT_GT(colour_distance(kContactMarkColor, c), kMinDistance)
          << entry.path() << " " << o.name;
      ++checked;
    }
  }
  EXPECT_GT(checked, 4);
}

}  // namespace
}  // namespace vdt::viz
