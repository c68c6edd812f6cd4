#pragma once
/// The One Euro filter (Casiez, Roussel, Vogel, "1 Euro Filter: A Simple
/// Speed-based Low-pass Filter for Noisy Input in Interactive Systems",
/// CHI 2012): a first-order low-pass whose cutoff rises with the speed of the
/// signal, trading jitter at rest for little lag in fast motion. Driven only
/// by the sample times passed in; allocation-free per call.

#include "vdt/core/pose.hpp"

namespace vdt::hand {

/// Parameters of a One Euro filter: cutoff = min_cutoff + beta * |speed|
/// (as in the paper). `beta` is per unit of speed, so it depends on the units: the
/// defaults suit a palm position in METRES at 60..120 Hz with about 0.8 mm
/// tracker noise (jitter at rest / 6, lag 1 mm at 0.01 m/s, 3 mm at 1 m/s;
/// docs/hand.md). The paper's beta = 0.007 is for screen pixels.
struct OneEuroParams {
  double min_cutoff = 1.0;  ///< cutoff at rest [Hz], > 0: lower = less jitter, more lag
  double beta = 50.0;       ///< cutoff increase per unit of speed [Hz per (unit/s)], >= 0
  double d_cutoff = 1.0;    ///< cutoff of the speed estimate [Hz], > 0
};

/// Defaults for an orientation driven by its angular speed [rad/s] (beta in
/// Hz per rad/s), for about 0.3 deg tracker noise: jitter at rest / 6, lag
/// under 2 deg up to 3 rad/s.
inline constexpr OneEuroParams kOrientationOneEuroParams{1.0, 5.0, 1.0};

/// Throws std::invalid_argument naming the value unless min_cutoff > 0,
/// d_cutoff > 0, beta >= 0 and all are finite.
void validate(const OneEuroParams& params);

/// The One Euro filter of one scalar signal.
class OneEuroFilter {
 public:
  /// Throws std::invalid_argument for bad parameters (see validate()).
  explicit OneEuroFilter(const OneEuroParams& params = {});

  /// Filters the value `x` sampled at time `t` [s] and returns the estimate.
  /// The first call after construction or reset() returns `x` unchanged.
  /// Throws std::invalid_argument unless t is finite and after the previous t.
  double filter(double t, double x);
  /// Forgets the history; the next sample starts afresh.
  void reset() { initialized_ = false; }

  const OneEuroParams& params() const { return params_; }
  /// The last estimate (undefined before the first sample).
  double value() const { return x_hat_; }
  /// The last filtered speed estimate [unit/s].
  double speed() const { return dx_hat_; }

 private:
  OneEuroParams params_;
  bool initialized_ = false;
  double t_prev_ = 0.0;
  double x_prev_ = 0.0;  // previous raw value
  double x_hat_ = 0.0;   // previous estimate
  double dx_hat_ = 0.0;  // previous filtered speed
};

/// Parameters of a PoseFilter: position per axis (metres) and orientation
/// (driven by the angular speed in rad/s).
struct PoseFilterParams {
  OneEuroParams position{};                               ///< for p_WP [m]
  OneEuroParams orientation = kOrientationOneEuroParams;  ///< for R_WP [rad]
};

/// Filters a stream of poses (e.g. the palm pose X_WP): the translation with a
/// One Euro filter per world axis; the rotation as a quaternion whose filtered
/// angular speed sets the cutoff, the estimate then slerping towards the new
/// sample by the filter's alpha (hemisphere kept continuous).
class PoseFilter {
 public:
  /// Throws std::invalid_argument for bad parameters.
  explicit PoseFilter(const PoseFilterParams& params = {});

  /// Filters the pose X_AB sampled at time `t` [s]; returns the estimate in A.
  /// Throws std::invalid_argument unless t is finite and after the previous t.
  Isometry3d filter(double t, const Isometry3d& X_AB);
  /// Forgets the history.
  void reset();

  const PoseFilterParams& params() const { return params_; }

 private:
  PoseFilterParams params_;
  OneEuroFilter axis_[3];
  bool initialized_ = false;
  double t_prev_ = 0.0;
  Quaterniond q_prev_ = Quaterniond::Identity();  // previous raw rotation
  Quaterniond q_hat_ = Quaterniond::Identity();   // previous estimate
  Vector3d w_hat_ = Vector3d::Zero();             // filtered angular velocity [rad/s]
};

}  // namespace vdt::hand
