// SPDX-License-Identifier: MIT
// Fuzz target: a TetGen mesh. The input holds both files: the .node text, a line "#--ele--" (a comment to
// TetGen), then the .ele text; without the line, all of it is the .node file and the .ele file is empty.
#include "fling/mesh/tetgen_reader.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fling::fuzz::text_of(data, size);
  static const std::string separator = "\n#--ele--\n";
  const size_t at = text.find(separator);
  std::string node = text.substr(0, at);
  std::string ele = at == std::string::npos ? std::string() : text.substr(at + separator.size());
  fling::fuzz::expect_only_input_errors(
      [&] { fling::read_tetgen_text(std::move(node), std::move(ele), "fuzz.node", "fuzz.ele"); });
  return 0;
}
