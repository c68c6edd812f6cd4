// libFuzzer target: a GUI input script (JSON Lines of timed events).

#include "fuzz_support.hpp"
#include "script.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = vdt::fuzz::as_text(data, size);
  vdt::fuzz::expect_clean_refusal([&] { (void)vdt::gui::parse_script(text, "fuzz.jsonl"); });
  return 0;
}
