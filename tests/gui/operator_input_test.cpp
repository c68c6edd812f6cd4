// OperatorInput: the mouse moves and turns the palm as documented, and each
// frame makes one sample on the simulated clock.

#include "operator_input.hpp"

#include <gtest/gtest.h>

#include <random>

namespace vdt::gui {
namespace {

render::Camera random_camera(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  render::Camera c;
  c.target = Vector3d(0.3 * u(rng), 0.3 + 0.2 * u(rng), 0.1 + 0.1 * u(rng));
  c.eye = c.target + Vector3d(1.5 * u(rng), 1.5 * u(rng), 0.5 + 0.6 * std::abs(u(rng)));
  c.fov_y = 0.5 + 0.3 * std::abs(u(rng));
  return c;
}

TEST(OperatorInput, DragKeepsThePalmUnderTheCursor) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> px(-80.0, 80.0);
  constexpr int kWidth = 1280, kHeight = 720;
  for (int trial = 0; trial < 200; ++trial) {
    const render::Camera camera = random_camera(rng);
    OperatorInput input(make_pose(camera.target + Vector3d(0.02, -0.01, 0.03)));
    const auto before = camera.project_to_pixel(input.X_WP().translation(), kWidth, kHeight);
    ASSERT_TRUE(before);
    const double dx = px(rng), dy = px(rng);
    const Vector3d p_before = input.X_WP().translation();
    const Matrix3d R = input.X_WP().linear();
    input.drag(dx, dy, camera, kHeight);
    const auto after = camera.project_to_pixel(input.X_WP().translation(), kWidth, kHeight);
    ASSERT_TRUE(after);
    EXPECT_NEAR(after->x() - before->x(), dx, 1e-6) << trial;
    EXPECT_NEAR(after->y() - before->y(), dy, 1e-6) << trial;
    // In the view plane: the depth along the line of sight stays; the orientation too.
    const Vector3d forward = -camera.X_WC().linear().col(2);
    EXPECT_NEAR(forward.dot(input.X_WP().translation() - p_before), 0.0, 1e-12);
    EXPECT_TRUE(R.isApprox(input.X_WP().linear()));
  }
}

TEST(OperatorInput, WheelMovesAlongTheLineOfSightAndShiftDragTurns) {
  render::Camera camera;
  camera.eye = Vector3d(0, 0, 2);
  camera.target = Vector3d(0, 0, 0);
  camera.up = Vector3d::UnitY();
  OperatorInput input(make_pose(Vector3d(0.1, 0.2, 0.3)));
  // Looking straight down: a notch forward pushes the palm 5 mm down.
  input.push(2, camera);
  EXPECT_TRUE(input.X_WP().translation().isApprox(Vector3d(0.1, 0.2, 0.29), 1e-12));
  input.push(-2, camera);
  EXPECT_TRUE(input.X_WP().translation().isApprox(Vector3d(0.1, 0.2, 0.3), 1e-12));
  // 100 px to the right turns 40 deg about the image's up (+Y here), in place.
  input.turn(100, 0, camera);
  EXPECT_NEAR(Eigen::AngleAxisd(input.X_WP().linear()).angle(), deg_to_rad(40), 1e-9);
  EXPECT_TRUE(Eigen::AngleAxisd(input.X_WP().linear()).axis().isApprox(Vector3d::UnitY(), 1e-9));
  EXPECT_TRUE(input.X_WP().translation().isApprox(Vector3d(0.1, 0.2, 0.3), 1e-12));
}

TEST(OperatorInput, SamplesAdvanceAFixedSixtiethAndCarryGestureAndKeys) {
  OperatorInput input;
  hand::HandSample s = input.next_sample();
  EXPECT_DOUBLE_EQ(s.t, kFramePeriod);
  EXPECT_EQ(s.flex_count, 5);
  EXPECT_EQ(s.mean_flex(), 0.0);
  EXPECT_FALSE(s.grip_close || s.grip_open);

  input.set_grasp_key(true);
  input.press_close();
  s = input.next_sample();
  EXPECT_EQ(s.mean_flex(), 1.0);
  EXPECT_TRUE(s.grip_close);
  // Keys are one sample only; the gesture lasts while held (key or button).
  s = input.next_sample();
  EXPECT_FALSE(s.grip_close);
  input.set_grasp_key(false);
  input.set_grasp_button(true);
  input.press_open();
  s = input.next_sample();
  EXPECT_EQ(s.mean_flex(), 1.0);
  EXPECT_TRUE(s.grip_open);
  input.set_grasp_button(false);
  EXPECT_EQ(input.next_sample().mean_flex(), 0.0);

  // Frame n is at exactly n / 60 s (counted, not summed), and the clock can be moved on.
  for (int i = 5; i < 6000; ++i)
    s = input.next_sample();
  EXPECT_EQ(s.t, 6000.0 / 60.0);
  input.set_time(200.0);
  EXPECT_EQ(input.next_sample().t, 200.0 + 1.0 / 60.0);
  EXPECT_EQ(input.frames(), 6001);
}

}  // namespace
}  // namespace vdt::gui
