// Fuzzes the browser's landmark message parser and the mapping after it
// (hand/landmarks.hpp): any bytes are a message or a refusal with a reason,
// never a crash or an exception, and a mapped sample has only finite numbers.

#include <cmath>

#include "fuzz_support.hpp"
#include "vdt/hand/landmarks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = vdt::fuzz::as_text(data, size);
  const vdt::hand::LandmarkParse parsed = vdt::hand::parse_landmark_message(text);
  if (!parsed.message) {
    if (parsed.error.empty())
      __builtin_trap();  // a refusal without a reason
    return 0;
  }
  // Mapped three times: calibration is skipped by a zero duration.
  vdt::hand::CalibrationParams calibration;
  calibration.duration = 0;
  vdt::hand::LandmarkMapper mapper(vdt::Isometry3d::Identity(), {}, calibration);
  for (int i = 0; i < 3; ++i) {
    const auto sample = mapper.map(*parsed.message);
    if (sample && sample->valid &&
        (!sample->X_WP.matrix().allFinite() || !std::isfinite(sample->mean_flex())))
      __builtin_trap();
  }
  return 0;
}
