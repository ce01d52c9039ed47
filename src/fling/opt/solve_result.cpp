// SPDX-License-Identifier: MIT
#include "fling/opt/solve_result.hpp"

namespace fling {

std::string_view to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::converged_objective: return "converged_objective";
    case SolveStatus::converged_gradient: return "converged_gradient";
    case SolveStatus::max_iterations: return "max_iterations";
    case SolveStatus::line_search_failed: return "line_search_failed";
    case SolveStatus::initial_rollout_failed: return "initial_rollout_failed";
  }
  return "?";
}

bool is_converged(SolveStatus status) {
  return status == SolveStatus::converged_objective || status == SolveStatus::converged_gradient;
}

}  // namespace fling
