// libFuzzer target: a scene file (vdt-scene JSON), parsed and validated. It is
// named as if it lay in scenes/ (scripts/fuzz.sh runs from the repository's
// root), so the bundled seeds' mesh files (scenes/parts/) are read too.

#include "fuzz_support.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/world/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = vdt::fuzz::as_text(data, size);
  vdt::fuzz::expect_clean_refusal([&] {
    const vdt::Scene scene = vdt::parse_scene(vdt::parse_json(text, {"scenes/fuzz.json"}),
                                            "scenes/fuzz.json");
    (void)vdt::load_scene_robot(scene);
  });
  return 0;
}
