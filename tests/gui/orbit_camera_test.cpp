// OrbitCamera: the named views match the renderer's presets, orbiting keeps
// the distance, panning keeps the target under the cursor, the top view has a
// valid up vector.

#include "orbit_camera.hpp"

#include <gtest/gtest.h>

namespace vdt::gui {
namespace {

const Eigen::AlignedBox3d kBox(Eigen::Vector3d(-0.2, -0.1, 0.0), Eigen::Vector3d(0.4, 0.5, 0.6));

TEST(OrbitCamera, NamedViewsLookLikeThePresets) {
  for (const render::CameraView view : {render::CameraView::kFront, render::CameraView::kSide,
                                        render::CameraView::kTop, render::CameraView::kIso}) {
    const render::Camera preset = render::camera_preset(view, kBox, 16.0 / 9.0);
    OrbitCamera orbit;
    orbit.set_view(view, kBox, 16.0 / 9.0);
    const render::Camera c = orbit.camera();
    EXPECT_TRUE(c.eye.isApprox(preset.eye, 1e-9)) << static_cast<int>(view);
    EXPECT_TRUE(c.target.isApprox(preset.target, 1e-9));
    EXPECT_NO_THROW(c.X_WC());
    // The same picture: the box's corners land on the same pixels.
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d corner = kBox.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k));
      const auto a = c.project_to_pixel(corner, 1280, 720),
                 b = preset.project_to_pixel(corner, 1280, 720);
      ASSERT_TRUE(a && b);
      EXPECT_NEAR((*a - *b).norm(), 0.0, 1e-6) << static_cast<int>(view) << " corner " << k;
    }
  }
}

TEST(OrbitCamera, OrbitKeepsTheDistancePanFollowsTheCursorZoomScales) {
  OrbitCamera orbit;
  orbit.set_view(render::CameraView::kIso, kBox, 1.5);
  const double d = orbit.distance;
  orbit.orbit(120, -300);
  EXPECT_NEAR((orbit.camera().eye - orbit.target).norm(), d, 1e-12);
  orbit.orbit(0, 10000);  // pitch stops at straight down
  EXPECT_NEAR(orbit.pitch, 0.5 * 3.14159265358979323846, 1e-12);
  EXPECT_NO_THROW(orbit.camera().X_WC());

  orbit.set_view(render::CameraView::kFront, kBox, 1.5);
  const render::Camera before = orbit.camera();
  const Eigen::Vector3d p = orbit.target;
  const auto at = before.project_to_pixel(p, 1200, 800);
  orbit.pan(30, -20, 800);
  const auto moved = orbit.camera().project_to_pixel(p, 1200, 800);
  ASSERT_TRUE(at && moved);
  EXPECT_NEAR(moved->x() - at->x(), 30, 1e-6);
  EXPECT_NEAR(moved->y() - at->y(), -20, 1e-6);

  const double d2 = orbit.distance;
  orbit.zoom(1);
  EXPECT_NEAR(orbit.distance, 0.9 * d2, 1e-12);
  orbit.zoom(-1);
  EXPECT_NEAR(orbit.distance, d2, 1e-12);
}

}  // namespace
}  // namespace vdt::gui
