// SPDX-License-Identifier: MIT
#pragma once
/// Runs one sweep point in a forked child with a wall-time budget and an address-space limit, so that a
/// point that runs out of time or memory is recorded as such and the sweep goes on. The child reports
/// by writing lines; the parent receives each as it arrives (a killed child's earlier lines are kept).
/// The parent must not have used OpenMP before forking (libgomp's threads do not survive a fork), so
/// all computing happens in children.
#include <functional>
#include <string>

namespace fling {

struct IsolatedOutcome {
  std::string status;        ///< finished | time_budget | out_of_memory | error: … | crashed: …
  double child_cpu = 0;      ///< s, user + system, from wait4
  double max_rss_mb = 0;     ///< the child's peak resident set
};

/// `work` runs in the child and reports through `send` (one line each, no newline). It may throw:
/// std::bad_alloc is out_of_memory, other exceptions are "error: what()".
IsolatedOutcome run_isolated(double budget_seconds, double memory_limit_gb,
                             const std::function<void(const std::function<void(const std::string&)>& send)>& work,
                             const std::function<void(const std::string&)>& on_line);

}  // namespace fling
