// SPDX-License-Identifier: MIT
#pragma once
// Time bounds of the "fails at once, without work first" tests. They bound the CPU time spent (this process's
// threads and every child process it has waited for, such as a `fling` run by run_cli), not the wall clock:
// the work done does not depend on how loaded the machine is (`make sanitize` next to other builds took 27 s
// of wall clock for HugeStepCountIsASizeErrorAtOnce's 4.4 CPU s). The bounds are stated for a Release build; one
// with AddressSanitizer (`make sanitize`) does the same work about five times slower (that test: 0.9 CPU s in
// Release, 4.4 under ASan + UBSan), so they scale by kSlowdown there.
#include <sys/resource.h>

#include <ctime>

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

/// CPU seconds used so far by this process and by its children that have been waited for.
inline double cpu_seconds() {
  timespec self{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &self);
  rusage children{};
  getrusage(RUSAGE_CHILDREN, &children);
  const auto seconds = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
  return self.tv_sec + 1e-9 * self.tv_nsec + seconds(children.ru_utime) + seconds(children.ru_stime);
}

}  // namespace fling::testing
