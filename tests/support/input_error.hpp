// SPDX-License-Identifier: MIT
#pragma once
// The message of the InputError that f throws ("" when it throws none): for tests of bad input.
#include <functional>
#include <string>

#include "fling/core/error.hpp"

namespace fling::testing {

inline std::string input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace fling::testing
