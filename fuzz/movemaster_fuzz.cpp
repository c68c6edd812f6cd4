// libFuzzer target: a MOVEMASTER drive-unit program, imported by simulating
// the unit.

#include "fuzz_support.hpp"
#include "vdt/movemaster/import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = vdt::fuzz::as_text(data, size);
  vdt::fuzz::expect_clean_refusal([&] { (void)vdt::import_movemaster(text, "fuzz.txt"); });
  return 0;
}
