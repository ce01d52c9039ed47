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

/// The start of a clock that reads `seconds` now (a resumed solve's log continues its times).
inline Clock::time_point started_seconds_ago(double seconds) {
  return Clock::now() - std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

}  // namespace fling
