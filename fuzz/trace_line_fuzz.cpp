// libFuzzer target: hand-sensor trace lines (vdt-hand-trace JSON Lines). The
// input is read as a whole trace, once strict and once skipping bad lines, so
// both the header and the sample lines are fuzzed.

#include <sstream>

#include "fuzz_support.hpp"
#include "vdt/hand/trace.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = vdt::fuzz::as_text(data, size);
  for (const bool skip : {false, true}) {
    vdt::fuzz::expect_clean_refusal([&] {
      std::istringstream in(text);
      vdt::hand::TraceReader reader(in, "fuzz.jsonl", skip);
      while (reader.next()) {
      }
    });
  }
  return 0;
}
