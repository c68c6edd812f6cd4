#pragma once
/// Grasp recognition from the glove's flex values, with hysteresis so that a
/// hand hovering near one threshold does not chatter between gestures.

#include "vdt/hand/trace.hpp"

namespace vdt::hand {

/// What the operator's hand is doing.
enum class Gesture { Open, Grasp };

/// "open" or "grasp".
const char* to_string(Gesture gesture);

/// Thresholds on the mean flex (0 straight .. 1 fully bent).
struct GestureParams {
  double grasp_threshold = 0.7;  ///< Open -> Grasp when the mean flex rises to >= this
  double open_threshold = 0.3;   ///< Grasp -> Open when the mean flex falls to <= this
};

/// A two-state recogniser: starts Open; changes only when the mean flex
/// crosses the threshold of the other state; unchanged in between.
class GestureRecognizer {
 public:
  /// Throws std::invalid_argument (naming the values) unless
  /// 0 <= open_threshold < grasp_threshold <= 1.
  explicit GestureRecognizer(const GestureParams& params = {});

  /// Feeds the mean flex [0, 1] of one sample and returns the gesture.
  /// Throws std::invalid_argument when mean_flex is not finite.
  Gesture update(double mean_flex);
  /// Feeds a sample; an invalid sample (sensor dropout) keeps the gesture.
  Gesture update(const HandSample& sample);

  /// The current gesture.
  Gesture gesture() const { return gesture_; }
  /// Back to Open.
  void reset() { gesture_ = Gesture::Open; }
  const GestureParams& params() const { return params_; }

 private:
  GestureParams params_;
  Gesture gesture_ = Gesture::Open;
};

}  // namespace vdt::hand
