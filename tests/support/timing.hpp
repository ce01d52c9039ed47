// SPDX-License-Identifier: MIT
#pragma once
// Wall-clock bounds of the "fails at once, without work first" tests are stated for a Release build; a build
// with AddressSanitizer (`make sanitize`) runs the same work several times slower (HugeStepCountIsASizeErrorAtOnce:
// ~1 s in Release, ~4 CPU s under ASan + UBSan), so the bounds scale by this factor there.

namespace fling::testing {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr double kSlowdown = 5.0;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr double kSlowdown = 5.0;
#else
inline constexpr double kSlowdown = 1.0;
#endif
#else
inline constexpr double kSlowdown = 1.0;
#endif

/// A bound of `release_seconds` in a Release build, scaled for this build.
inline constexpr double time_bound(double release_seconds) { return release_seconds * kSlowdown; }

}  // namespace fling::testing
