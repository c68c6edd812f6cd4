#include "vdt/hand/one_euro.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "vdt/core/units.hpp"

namespace vdt::hand {
namespace {

constexpr double kRate = 120.0;    // samples per second
constexpr double kNoise = 0.0008;  // tracker noise, RMS per axis [m]
constexpr int kSettle = 2 * 120;   // samples ignored while the filter settles

struct Stats {
  double raw_rms = 0;     // RMS of the added noise
  double error_rms = 0;   // RMS of filtered(noisy) - truth
  double jitter_rms = 0;  // RMS of filtered(noisy) - filtered(clean): the noise left
  double final_lag = 0;   // truth - filtered(clean) at the end
};

// Filters x = speed * t plus seeded noise for 10 s with the default parameters.
Stats run_ramp(double speed, unsigned seed) {
  OneEuroFilter noisy, clean;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, kNoise);
  double se = 0, sj = 0, sr = 0;
  int n = 0;
  Stats s;
  for (int i = 0; i < 10 * 120; ++i) {
    const double t = i / kRate, x = speed * t, e = noise(rng);
    const double yn = noisy.filter(t, x + e), yc = clean.filter(t, x);
    if (i < kSettle)
      continue;
    se += (yn - x) * (yn - x);
    sj += (yn - yc) * (yn - yc);
    sr += e * e;
    ++n;
    s.final_lag = x - yc;
  }
  s.raw_rms = std::sqrt(sr / n);
  s.error_rms = std::sqrt(se / n);
  s.jitter_rms = std::sqrt(sj / n);
  return s;
}

TEST(OneEuroParams, Validated) {
  EXPECT_NO_THROW(validate(OneEuroParams{}));
  EXPECT_NO_THROW(validate(kOrientationOneEuroParams));
  EXPECT_NO_THROW(validate({1.0, 0.0, 1.0}));
  EXPECT_THROW(validate({0.0, 1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(validate({1.0, -1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(validate({1.0, 1.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(validate({std::nan(""), 1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(OneEuroFilter({-2.0, 1.0, 1.0}), std::invalid_argument);
  try {
    validate({-2.5, 1.0, 1.0});
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("-2.5"), std::string::npos) << e.what();
  }
}

TEST(OneEuroFilter, ConstantPassesUnchanged) {
  OneEuroFilter f;
  for (int i = 0; i < 500; ++i)
    EXPECT_EQ(f.filter(i / kRate, 0.4321), 0.4321);
}

TEST(OneEuroFilter, FirstSampleAndResetPassThrough) {
  OneEuroFilter f;
  EXPECT_EQ(f.filter(5.0, 1.0), 1.0);
  EXPECT_LT(f.filter(5.01, 2.0), 2.0);
  f.reset();
  EXPECT_EQ(f.filter(1.0, -3.0), -3.0);  // time may restart after reset
  EXPECT_EQ(f.value(), -3.0);
}

TEST(OneEuroFilter, TimeMustIncrease) {
  OneEuroFilter f;
  f.filter(1.0, 0.0);
  EXPECT_THROW(f.filter(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(f.filter(0.5, 0.0), std::invalid_argument);
  EXPECT_THROW(f.filter(std::numeric_limits<double>::quiet_NaN(), 0.0), std::invalid_argument);
}

TEST(OneEuroFilter, StepResponseConvergesMonotonically) {
  OneEuroFilter f;
  f.filter(0.0, 0.0);
  double previous = 0.0;
  for (int i = 1; i <= 120; ++i) {
    const double y = f.filter(i / kRate, 0.1);  // a 10 cm step
    EXPECT_GE(y, previous);
    EXPECT_LE(y, 0.1);
    previous = y;
  }
  EXPECT_NEAR(previous, 0.1, 1e-4);  // within 0.1 mm after 1 s
}

TEST(OneEuroFilter, DrivenByTimestampsOnly) {
  // The same samples give the same output, and a different rate is handled
  // through the timestamps: after 1 s both have converged on the step.
  for (double rate : {60.0, 120.0, 240.0}) {
    OneEuroFilter a, b;
    a.filter(0.0, 0.0);
    b.filter(0.0, 0.0);
    double ya = 0, yb = 0;
    for (int i = 1; i <= static_cast<int>(rate); ++i) {
      ya = a.filter(i / rate, 0.05);
      yb = b.filter(i / rate, 0.05);
    }
    EXPECT_EQ(ya, yb);
    EXPECT_NEAR(ya, 0.05, 1e-4) << rate;
  }
}

TEST(OneEuroFilter, ReducesNoiseAtRest) {
  const Stats s = run_ramp(0.0, 1);
  EXPECT_NEAR(s.raw_rms, kNoise, 0.1 * kNoise);
  EXPECT_LT(s.error_rms, 0.25 * s.raw_rms);
}

TEST(OneEuroFilter, ReducesNoiseOnSlowMotion) {
  // 0.8 mm noise on 0.1 m/s at 120 Hz: the noise left is well below the raw
  // noise. (The total error also holds the lag of a first-order filter,
  // v * tau, bounded separately.)
  for (unsigned seed : {1u, 2u, 3u}) {
    const Stats s = run_ramp(0.1, seed);
    EXPECT_LT(s.jitter_rms, 0.5 * s.raw_rms) << seed;
    EXPECT_LT(s.final_lag, 0.004);
    EXPECT_GT(s.final_lag, 0.0);
    EXPECT_LT(s.error_rms, s.final_lag + s.jitter_rms);
  }
}

TEST(OneEuroFilter, LagBoundedOnFastMotion) {
  // At 1 m/s the cutoff rises and the lag stays a few millimetres (< 5 ms).
  const Stats fast = run_ramp(1.0, 4);
  EXPECT_LT(fast.final_lag, 0.005);
  EXPECT_LT(fast.error_rms, 0.005);
  // The speed adaptation: lag in time shrinks as the speed grows.
  const Stats slow = run_ramp(0.1, 4);
  EXPECT_LT(fast.final_lag / 1.0, 0.5 * slow.final_lag / 0.1);
}

TEST(OneEuroFilter, BetaZeroIsAPlainLowPass) {
  // With beta = 0 the cutoff is min_cutoff: alpha = 1 / (1 + 120 / (2 pi)).
  OneEuroFilter f({1.0, 0.0, 1.0});
  f.filter(0.0, 0.0);
  const double alpha = 1.0 / (1.0 + kRate / (2.0 * kPi));
  EXPECT_NEAR(f.filter(1.0 / kRate, 1.0), alpha, 1e-12);
}

// ---------------------------------------------------------------- poses

Isometry3d pose_at(double t, double speed, double angular_speed) {
  const Vector3d axis = Vector3d(1, 2, 3).normalized();
  return make_pose(Vector3d(0.3, 0.2, 0.1) + speed * t * Vector3d(1, -1, 0.5).normalized(),
                   Eigen::AngleAxisd(angular_speed * t, axis).toRotationMatrix());
}

TEST(PoseFilter, ConstantPosePassesUnchanged) {
  PoseFilter f;
  const Isometry3d X = pose_at(1.0, 0.1, 0.7);
  for (int i = 0; i < 300; ++i) {
    const Isometry3d Y = f.filter(i / kRate, X);
    EXPECT_LT((Y.translation() - X.translation()).norm(), 1e-15);
    EXPECT_LT(rotation_angle_between(Y.linear(), X.linear()), 1e-7);
  }
}

TEST(PoseFilter, HemisphereFlipsDoNotMatter) {
  // The same rotation given as q and -q on alternate samples: no effect.
  PoseFilter f;
  const Quaterniond q(Eigen::AngleAxisd(2.5, Vector3d(0, 1, 1).normalized()));
  for (int i = 0; i < 100; ++i) {
    Isometry3d X = Isometry3d::Identity();
    X.linear() = (i % 2 ? q : Quaterniond(-q.coeffs())).toRotationMatrix();
    const Isometry3d Y = f.filter(i / kRate, X);
    EXPECT_LT(rotation_angle_between(Y.linear(), q.toRotationMatrix()), 1e-7);
  }
}

TEST(PoseFilter, KeepsRotationsOrthonormalAndTracksARotation) {
  // A turn of 3 rad/s with 0.3 deg noise per axis, and a translation at 0.5 m/s.
  PoseFilter f;
  std::mt19937 rng(99);
  std::normal_distribution<double> noise(0.0, deg_to_rad(0.3));
  std::normal_distribution<double> position_noise(0.0, kNoise);
  double worst_angle = 0, sum_position_error = 0;
  int n = 0;
  for (int i = 0; i < 600; ++i) {
    const double t = i / kRate;
    const Isometry3d truth = pose_at(t, 0.5, 3.0);
    const Vector3d e(noise(rng), noise(rng), noise(rng));
    Isometry3d X = truth;
    X.linear() = truth.linear() * Eigen::AngleAxisd(e.norm(), e.normalized()).toRotationMatrix();
    X.translation() += Vector3d(position_noise(rng), position_noise(rng), position_noise(rng));
    const Isometry3d Y = f.filter(t, X);

    // A proper rotation at every step.
    const Matrix3d R = Y.linear();
    ASSERT_LT((R.transpose() * R - Matrix3d::Identity()).norm(), 1e-12);
    ASSERT_NEAR(R.determinant(), 1.0, 1e-12);
    if (i < kSettle)
      continue;
    worst_angle = std::max(worst_angle, rotation_angle_between(R, truth.linear()));
    sum_position_error += (Y.translation() - truth.translation()).norm();
    ++n;
  }
  EXPECT_LT(worst_angle, deg_to_rad(3.0));   // tracks the turn: lag under 3 deg
  EXPECT_LT(sum_position_error / n, 0.008);  // and the translation within 8 mm (lag 3 mm per axis)
}

TEST(PoseFilter, ReducesOrientationNoiseAtRest) {
  PoseFilter f;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, deg_to_rad(0.3));
  const Isometry3d truth = pose_at(0.0, 0.0, 0.0);
  double raw = 0, filtered = 0;
  for (int i = 0; i < 1200; ++i) {
    const Vector3d e(noise(rng), noise(rng), noise(rng));
    Isometry3d X = truth;
    X.linear() = truth.linear() * Eigen::AngleAxisd(e.norm(), e.normalized()).toRotationMatrix();
    const Isometry3d Y = f.filter(i / kRate, X);
    if (i < kSettle)
      continue;
    raw += e.squaredNorm();
    const double a = rotation_angle_between(Y.linear(), truth.linear());
    filtered += a * a;
  }
  EXPECT_LT(std::sqrt(filtered), 0.3 * std::sqrt(raw));
}

TEST(PoseFilter, ResetAndTime) {
  PoseFilter f;
  const Isometry3d A = pose_at(0.0, 0.0, 0.0), B = pose_at(1.0, 0.2, 1.0);
  f.filter(0.0, A);
  EXPECT_THROW(f.filter(0.0, B), std::invalid_argument);
  f.reset();
  const Isometry3d Y = f.filter(0.0, B);
  EXPECT_TRUE(Y.isApprox(B, 1e-9));
  EXPECT_THROW(PoseFilter({OneEuroParams{}, OneEuroParams{1.0, -1.0, 1.0}}), std::invalid_argument);
}

}  // namespace
}  // namespace vdt::hand
