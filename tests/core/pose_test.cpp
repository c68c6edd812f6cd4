#include "vdt/core/pose.hpp"

#include <gtest/gtest.h>

#include <random>

#include "vdt/core/units.hpp"

namespace vdt {
namespace {

TEST(Pose, ElementaryRotationsAreRightHanded) {
  EXPECT_TRUE((rot_z(kPi / 2) * Vector3d::UnitX()).isApprox(Vector3d::UnitY(), 1e-15));
  EXPECT_TRUE((rot_x(kPi / 2) * Vector3d::UnitY()).isApprox(Vector3d::UnitZ(), 1e-15));
  EXPECT_TRUE((rot_y(kPi / 2) * Vector3d::UnitZ()).isApprox(Vector3d::UnitX(), 1e-15));
}

TEST(Pose, RpyRoundTripOnSeededRandomAngles) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> angle(-kPi, kPi), half(-kPi / 2 + 1e-3, kPi / 2 - 1e-3);
  for (int i = 0; i < 10000; ++i) {
    const Vector3d rpy(angle(rng), half(rng), angle(rng));
    const Matrix3d R = rpy_to_matrix(rpy);
    EXPECT_LT((rpy_to_matrix(matrix_to_rpy(R)) - R).norm(), 1e-12);
    EXPECT_LT((matrix_to_rpy(R) - rpy).norm(), 1e-9);
  }
}

TEST(Pose, RpyIsAboutTheMovingAxes) {
  // Roll 90 then pitch 90 about the new y: x stays on the first roll axis' image.
  const Matrix3d R = rpy_to_matrix(Vector3d(kPi / 2, 0, 0));
  EXPECT_TRUE((R * Vector3d::UnitY()).isApprox(Vector3d::UnitZ(), 1e-15));
  EXPECT_TRUE(
      rpy_to_matrix(Vector3d(0.1, 0.2, 0.3)).isApprox(rot_x(0.1) * rot_y(0.2) * rot_z(0.3), 1e-15));
}

TEST(Pose, GimbalLockStillRoundTrips) {
  const Matrix3d R = rpy_to_matrix(Vector3d(0.3, kPi / 2, -0.2));
  EXPECT_LT((rpy_to_matrix(matrix_to_rpy(R)) - R).norm(), 1e-9);
}

TEST(Pose, WrapAngle) {
  EXPECT_DOUBLE_EQ(wrap_angle(3 * kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
  EXPECT_NEAR(wrap_angle(2 * kPi + 0.5), 0.5, 1e-15);
  EXPECT_NEAR(wrap_angle(-0.5 - 4 * kPi), -0.5, 1e-14);
}

TEST(Pose, RotationAngleBetween) {
  EXPECT_NEAR(rotation_angle_between(Matrix3d::Identity(), rot_z(0.25)), 0.25, 1e-15);
  EXPECT_NEAR(rotation_angle_between(rot_x(0.1), rot_x(0.1)), 0.0, 1e-15);
  EXPECT_NEAR(rotation_angle_between(Matrix3d::Identity(), rot_y(kPi)), kPi, 1e-12);
  EXPECT_NEAR(rotation_angle_between(Matrix3d::Identity(), rot_y(1e-9)), 1e-9, 1e-18);
}

}  // namespace
}  // namespace vdt
