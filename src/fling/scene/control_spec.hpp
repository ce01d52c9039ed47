// SPDX-License-Identifier: MIT
#pragma once
/// The scene's "control" section: the closed loop's defaults for this task (`fling control`, docs/feedback.md).
/// Command-line flags and Python's arguments override each. No JSON here.
#include <optional>
#include <string>

namespace fling {

struct ControlSpec {
  std::optional<double> tick;         ///< MPC: s between re-plans, a multiple of h
  std::optional<int> iterations;      ///< MPC: Gauss–Newton iterations per re-plan, ≥ 1
  std::optional<double> time_budget;  ///< MPC: s per re-plan, ≥ 0
  std::string where = "/control";
};

}  // namespace fling
