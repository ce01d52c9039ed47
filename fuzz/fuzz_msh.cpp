// SPDX-License-Identifier: MIT
// Fuzz target: a Gmsh ASCII mesh (format 2.2 or 4.1, as its $MeshFormat says) through read_msh's parser,
// tag resolution and mesh validation.
#include "fling/mesh/msh_reader.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fling::fuzz::expect_only_input_errors([&] { fling::read_msh_text(fling::fuzz::text_of(data, size), "fuzz.msh"); });
  return 0;
}
