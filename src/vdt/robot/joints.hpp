#pragma once
/// The joint values of an arm's chain, Q1..QN (robot/arm.hpp): revolute and
/// continuous joints in rad, prismatic ones in m. N is 1 to kMaxArmJoints;
/// a default-constructed Joints holds the RV-M1's five (J1..J5), all zero.
/// Fixed capacity, so copying one allocates nothing (sim copies them at
/// every step).

#include <algorithm>
#include <array>
#include <cassert>
#include <cstddef>
#include <initializer_list>

namespace vdt {

/// Most movable joints on an arm's chain (the 1 to 12).
inline constexpr int kMaxArmJoints = 12;

/// Number of the RV-M1's arm joints (J1..J5), the size of a default Joints.
inline constexpr int kNumJoints = 5;

/// Joint values Q1..QN [rad or m].
class Joints {
 public:
  /// The RV-M1's five joints, all zero.
  Joints() = default;
  /// `n` joints (1..kMaxArmJoints), all zero.
  explicit Joints(int n) : n_(n) { assert(n >= 0 && n <= kMaxArmJoints); }
  /// The given values, in order.
  Joints(std::initializer_list<double> values) : n_(static_cast<int>(values.size())) {
    assert(values.size() <= kMaxArmJoints);
    std::copy(values.begin(), values.end(), v_.begin());
  }

  size_t size() const { return static_cast<size_t>(n_); }
  double& operator[](size_t i) { return v_[i]; }
  double operator[](size_t i) const { return v_[i]; }
  double* data() { return v_.data(); }
  const double* data() const { return v_.data(); }
  double* begin() { return v_.data(); }
  double* end() { return v_.data() + n_; }
  const double* begin() const { return v_.data(); }
  const double* end() const { return v_.data() + n_; }
  void fill(double value) { std::fill(begin(), end(), value); }

  bool operator==(const Joints& other) const {
    return n_ == other.n_ && std::equal(begin(), end(), other.begin());
  }

 private:
  std::array<double, kMaxArmJoints> v_{};
  int n_ = kNumJoints;
};

}  // namespace vdt
