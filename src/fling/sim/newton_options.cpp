// SPDX-License-Identifier: MIT
#include "fling/sim/newton_options.hpp"

#include "fling/core/error.hpp"

namespace fling {

void NewtonOptions::validate(const std::string& where) const {
  FLING_CHECK(tolerance > 0, "", where + "/tolerance", std::to_string(tolerance), "must be positive");
  FLING_CHECK(step_tolerance >= 0, "", where + "/step_tolerance", std::to_string(step_tolerance),
              "must be non-negative");
  FLING_CHECK(max_iterations >= 1, "", where + "/max_iterations", std::to_string(max_iterations), "must be at least 1");
  FLING_CHECK(max_line_search >= 1, "", where + "/max_line_search", std::to_string(max_line_search),
              "must be at least 1");
  FLING_CHECK(armijo > 0 && armijo < 0.5, "", where + "/armijo", std::to_string(armijo), "must lie in (0, 0.5)");
  FLING_CHECK(branch_selection_depth >= 0 && branch_selection_depth <= 6, "", where + "/branch_selection_depth",
              std::to_string(branch_selection_depth), "must lie in [0, 6] (halvings of the time step)");
  FLING_CHECK(chord_contraction >= 0 && chord_contraction < 1, "", where + "/chord_contraction",
              std::to_string(chord_contraction), "must lie in [0, 1) (0: a fresh factorization every iteration)");
}

std::string_view to_string(StepStatus status) {
  switch (status) {
    case StepStatus::converged: return "converged";
    case StepStatus::max_iterations: return "max_iterations";
    case StepStatus::line_search_failed: return "line_search_failed";
    case StepStatus::invalid_start: return "invalid_start";
    case StepStatus::unstable_solution: return "unstable_solution";
  }
  return "?";
}

}  // namespace fling
