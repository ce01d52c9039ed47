// SPDX-License-Identifier: MIT
#include "fling/core/build_info.hpp"

#ifndef FLING_ARCH_NAME
#error "FLING_ARCH_NAME is set by cmake/FlingArch.cmake"
#endif
#ifndef FLING_VERSION
#error "FLING_VERSION is set by CMakeLists.txt"
#endif

namespace fling {

std::string build_arch() { return FLING_ARCH_NAME; }

std::string build_description() {
  return std::string("fling ") + FLING_VERSION + " (-march=" + FLING_ARCH_NAME + ")";
}

}  // namespace fling
