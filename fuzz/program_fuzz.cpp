// libFuzzer target: a program file (vdt-program JSON), validated against the
// bundled robot's forward kinematics, read both ways: as a whole document
// (program_from_json) and streamed as load_program reads files.

#include "fuzz_support.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/program/program_io.hpp"
#include "vdt/program/program_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = vdt::fuzz::as_text(data, size);
  vdt::fuzz::expect_clean_refusal([&] {
    const vdt::Program p =
        vdt::program_from_json(vdt::parse_json(text, {"fuzz.json"}), "fuzz.json");
    // What was accepted must write out (no inf, no null).
    (void)vdt::program_to_json(p).dump();
  });
  vdt::fuzz::expect_clean_refusal([&] {
    const vdt::Program p = vdt::internal::parse_program_text(text, "fuzz.json");
    (void)vdt::program_to_json(p).dump();
  });
  return 0;
}
