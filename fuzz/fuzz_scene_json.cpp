// SPDX-License-Identifier: MIT
// Fuzz target: a scene file's JSON through the real reader (JSON → SceneSpec), as if it were scenes/fuzz.json,
// so that relative paths (robots/…/arms.json) resolve as for the repository's scenes.
#include "fling/scene/scene_spec.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string folder = std::string(FLING_SOURCE_DIR) + "/scenes";
  fling::fuzz::expect_only_input_errors(
      [&] { fling::read_scene_text(fling::fuzz::text_of(data, size), folder + "/fuzz.json", folder); });
  return 0;
}
