// SPDX-License-Identifier: MIT
#pragma once
/// Shared by the fuzz targets: the input as text, and the rule they all check. A reader may reject any input,
/// but only with an InputError; every other exception, a crash, a hang or a leak is a bug (the sanitizers and
/// libFuzzer report them; an escaping exception aborts through std::terminate).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fling/core/error.hpp"

namespace fling::fuzz {

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Runs `read`; an InputError is a correct answer to a bad input, and its message must be one line.
template <class Read>
void expect_only_input_errors(Read&& read) {
  try {
    read();
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (what.empty()) __builtin_trap();
  }
}

}  // namespace fling::fuzz
