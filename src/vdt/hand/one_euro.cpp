#include "vdt/hand/one_euro.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "vdt/core/units.hpp"

namespace vdt::hand {

namespace {

// Smoothing factor of a first-order low-pass with cutoff `cutoff` [Hz] over a
// step of `dt` [s]: alpha = 1 / (1 + tau / dt), tau = 1 / (2 pi f_c), as in the paper.
double smoothing_factor(double cutoff, double dt) {
  const double tau = 1.0 / (2.0 * kPi * cutoff);
  return 1.0 / (1.0 + tau / dt);
}

void check_time(bool initialized, double t_prev, double t) {
  if (!std::isfinite(t) || (initialized && !(t > t_prev))) {
    std::ostringstream ss;
    ss.precision(9);
    ss << "One Euro filter: time " << t << " s is not after the previous sample's " << t_prev
       << " s";
    throw std::invalid_argument(ss.str());
  }
}

}  // namespace

void validate(const OneEuroParams& p) {
  if (!(std::isfinite(p.min_cutoff) && p.min_cutoff > 0.0 && std::isfinite(p.d_cutoff) &&
        p.d_cutoff > 0.0 && std::isfinite(p.beta) && p.beta >= 0.0)) {
    std::ostringstream ss;
    ss << "OneEuroParams: need min_cutoff > 0, d_cutoff > 0, beta >= 0, got min_cutoff = "
       << p.min_cutoff << " Hz, beta = " << p.beta << ", d_cutoff = " << p.d_cutoff << " Hz";
    throw std::invalid_argument(ss.str());
  }
}

OneEuroFilter::OneEuroFilter(const OneEuroParams& params) : params_(params) {
  validate(params_);
}

double OneEuroFilter::filter(double t, double x) {
  check_time(initialized_, t_prev_, t);
  if (!initialized_) {
    initialized_ = true;
    t_prev_ = t;
    x_prev_ = x_hat_ = x;
    dx_hat_ = 0.0;
    return x;
  }
  const double dt = t - t_prev_;

  // Speed from the raw values (as in the authors' reference code), low-passed.
  const double dx = (x - x_prev_) / dt;
  dx_hat_ += smoothing_factor(params_.d_cutoff, dt) * (dx - dx_hat_);

  // The cutoff grows with the speed (as in the paper), then the value is low-passed.
  const double cutoff = params_.min_cutoff + params_.beta * std::abs(dx_hat_);
  x_hat_ += smoothing_factor(cutoff, dt) * (x - x_hat_);

  t_prev_ = t;
  x_prev_ = x;
  return x_hat_;
}

PoseFilter::PoseFilter(const PoseFilterParams& params)
    : params_(params),
      axis_{OneEuroFilter(params.position), OneEuroFilter(params.position),
            OneEuroFilter(params.position)} {
  validate(params_.orientation);
}

void PoseFilter::reset() {
  for (auto& a : axis_)
    a.reset();
  initialized_ = false;
}

Isometry3d PoseFilter::filter(double t, const Isometry3d& X_AB) {
  check_time(initialized_, t_prev_, t);
  Quaterniond q(X_AB.linear());
  q.normalize();

  // Position: one scalar filter per axis.
  Isometry3d X_hat = Isometry3d::Identity();
  for (int i = 0; i < 3; ++i)
    X_hat.translation()[i] = axis_[i].filter(t, X_AB.translation()[i]);

  if (!initialized_) {
    initialized_ = true;
    t_prev_ = t;
    q_prev_ = q_hat_ = q;
    w_hat_.setZero();
    X_hat.linear() = q.toRotationMatrix();
    return X_hat;
  }
  const double dt = t - t_prev_;

  // Keep the sample in the hemisphere of the previous one (q and -q are the
  // same rotation), so the step and the slerp take the short way.
  if (q.dot(q_prev_) < 0.0)
    q.coeffs() = -q.coeffs();

  // Angular velocity (in the previous sample's frame) from the raw step, low-passed.
  const Eigen::AngleAxisd step(q_prev_.conjugate() * q);
  const Vector3d w = step.axis() * (step.angle() / dt);
  w_hat_ += smoothing_factor(params_.orientation.d_cutoff, dt) * (w - w_hat_);

  // Cutoff from the angular speed, then slerp the estimate towards the sample.
  const auto& p = params_.orientation;
  const double cutoff = p.min_cutoff + p.beta * w_hat_.norm();
  q_hat_ = q_hat_.slerp(smoothing_factor(cutoff, dt), q).normalized();

  t_prev_ = t;
  q_prev_ = q;
  X_hat.linear() = q_hat_.toRotationMatrix();
  return X_hat;
}

}  // namespace vdt::hand
