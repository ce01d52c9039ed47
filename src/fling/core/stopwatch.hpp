// SPDX-License-Identifier: MIT
#pragma once
/// Wall time for the solvers' logs: one clock, one conversion.
#include <chrono>

namespace fling {

using Clock = std::chrono::steady_clock;

/// Seconds from `start` to now.
inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace fling
