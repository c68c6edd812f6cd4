// libFuzzer target: a scene file (vdt-scene JSON), parsed and validated.

#include "fuzz_support.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/world/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = vdt::fuzz::as_text(data, size);
  vdt::fuzz::expect_clean_refusal([&] {
    const vdt::Scene scene = vdt::parse_scene(vdt::parse_json(text, {"fuzz.json"}), "fuzz.json");
    (void)vdt::load_scene_robot(scene);
  });
  return 0;
}
