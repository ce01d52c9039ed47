// SPDX-License-Identifier: MIT
#pragma once
/// What this build of fling is: its version and the instruction set it was compiled for (CMake FLING_ARCH),
/// so that summaries and benchmark figures say which build produced them.
#include <string>

namespace fling {

/// The -march value the library was built with ("x86-64-v3", "native", …; "none": the compiler's default).
std::string build_arch();

/// "fling 0.1.0 (-march=x86-64-v3)".
std::string build_description();

}  // namespace fling
