// SPDX-License-Identifier: MIT
#pragma once
// The message of the InputError that f throws ("" when it throws none): for tests of bad input (mesh_checks.hpp's
// input_error_of returns the error itself).
#include <functional>
#include <string>

#include "fling/core/error.hpp"

namespace fling::testing {

inline std::string input_error_message(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace fling::testing
