// SPDX-License-Identifier: MIT
#pragma once
/// Wall and process CPU time. On a shared, loaded machine the CPU time (every thread of this process) is the
/// more repeatable figure: it does not count the time other processes held the cores.
#include <time.h>

namespace fling {

struct ClockReading {
  double wall = 0;  ///< s, monotonic
  double cpu = 0;   ///< s, CLOCK_PROCESS_CPUTIME_ID (summed over threads)
};

inline double seconds_of(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

inline ClockReading read_clocks() { return {seconds_of(CLOCK_MONOTONIC), seconds_of(CLOCK_PROCESS_CPUTIME_ID)}; }

}  // namespace fling
