#include "vdt/hand/gesture.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vdt::hand {

const char* to_string(Gesture gesture) {
  switch (gesture) {
    case Gesture::Open:
      return "open";
    case Gesture::Grasp:
      return "grasp";
  }
  return "?";
}

GestureRecognizer::GestureRecognizer(const GestureParams& params) : params_(params) {
  const double lo = params.open_threshold, hi = params.grasp_threshold;
  if (!(lo >= 0.0 && hi <= 1.0 && lo < hi)) {
    std::ostringstream ss;
    ss << "GestureParams: need 0 <= open_threshold < grasp_threshold <= 1, got open_threshold = "
       << lo << ", grasp_threshold = " << hi;
    throw std::invalid_argument(ss.str());
  }
}

Gesture GestureRecognizer::update(double mean_flex) {
  if (!std::isfinite(mean_flex)) {
    std::ostringstream ss;
    ss << "GestureRecognizer: mean flex is not finite: " << mean_flex;
    throw std::invalid_argument(ss.str());
  }
  // Hysteresis: each state is left only past the other state's threshold.
  if (gesture_ == Gesture::Open && mean_flex >= params_.grasp_threshold)
    gesture_ = Gesture::Grasp;
  else if (gesture_ == Gesture::Grasp && mean_flex <= params_.open_threshold)
    gesture_ = Gesture::Open;
  return gesture_;
}

Gesture GestureRecognizer::update(const HandSample& sample) {
  if (!sample.valid || sample.flex_count == 0)
    return gesture_;
  return update(sample.mean_flex());
}

}  // namespace vdt::hand
