// SPDX-License-Identifier: MIT
#include "fling/opt/line_search.hpp"

#include <algorithm>
#include <cmath>

#include "fling/opt/spline/knot_objective.hpp"

namespace fling {
namespace {

/// Halvings of α per line search while λ can still grow (α ≥ 1/64).
constexpr int kDampedHalvings = 7;

}  // namespace

bool at_round_off(double predicted_decrease, double objective) {
  return predicted_decrease <= kRoundOffDecrease * std::abs(objective);
}

bool objective_stalled(const std::vector<IterationLog>& log, double objective, double relative_decrease) {
  if (static_cast<int>(log.size()) < kStallWindow) return false;
  double after = objective;
  for (auto it = log.rbegin(); it != log.rbegin() + kStallWindow; ++it) {
    if (it->objective - after > relative_decrease * std::abs(it->objective)) return false;
    after = it->objective;
  }
  return true;
}

int line_search_halvings(bool last_attempt, int max_line_search) {
  return last_attempt ? max_line_search : std::min(max_line_search, kDampedHalvings);
}

bool Damping::grow(double by) {
  lambda = std::max(floor, by * lambda);
  return lambda <= ceiling;
}

LineSearchStep backtracking_line_search(const Problem& problem, int halvings, const CandidateMaker& make,
                                        const DecreaseTest& sufficient, const CandidateKeeper& keep,
                                        SolveResult& result, std::vector<StepData>* recycled) {
  LineSearchStep step;
  Candidate candidate;
  double alpha = 1.0;
  for (int halving = 0; halving < halvings; ++halving, alpha *= 0.5) {
    ++step.rollouts;
    if (recycled) recycle_step_data(candidate.trajectory, *recycled);
    if (!make(alpha, candidate)) continue;
    std::vector<double> terms;
    double value = objective_value(problem, trajectory_ref(problem, candidate.trajectory, candidate.controls), &terms);
    if (problem.spline) {
      std::vector<double> spline_terms;
      value += spline_terms_value(problem, candidate.knots, &spline_terms);
      terms.insert(terms.end(), spline_terms.begin(), spline_terms.end());
    }
    if (!sufficient(alpha, value) || !keep(candidate)) continue;
    step.accepted = true;
    step.alpha = alpha;
    step.previous_objective = result.objective;
    result.controls = std::move(candidate.controls);
    if (problem.spline) result.knots = std::move(candidate.knots);
    std::swap(result.trajectory, candidate.trajectory);
    if (recycled) recycle_step_data(candidate.trajectory, *recycled);
    result.objective = value;
    result.term_values = std::move(terms);
    break;
  }
  return step;
}

IterationLog accepted_step_log(double lambda, double alpha, bool exact_hessian, int rollouts, double solve_seconds,
                               double rollout_seconds) {
  IterationLog log;
  log.lambda = lambda;
  log.alpha = alpha;
  log.exact_hessian = exact_hessian;
  log.rollouts = rollouts;
  log.solve_seconds = solve_seconds;
  log.rollout_seconds = rollout_seconds;
  return log;
}

}  // namespace fling
