// libFuzzer target: a teaching session file (vdt-teach-session JSON: scene,
// trace, program, undo history), read strictly by workflow::parse_session.

#include "fuzz_support.hpp"
#include "vdt/workflow/session_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = vdt::fuzz::as_text(data, size);
  vdt::fuzz::expect_clean_refusal([&] {
    const vdt::workflow::SessionFile f = vdt::workflow::parse_session(text, "fuzz.json");
    // What was accepted must write out (no inf, no null).
    (void)f.scene.dump();
  });
  return 0;
}
