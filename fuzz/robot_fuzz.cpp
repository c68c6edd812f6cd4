// libFuzzer target: a robot description (vdt-robot JSON).

#include "fuzz_support.hpp"
#include "vdt/robot/robot_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = vdt::fuzz::as_text(data, size);
  vdt::fuzz::expect_clean_refusal([&] { (void)vdt::parse_robot_model(text, "fuzz.json"); });
  return 0;
}
