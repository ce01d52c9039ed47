// SPDX-License-Identifier: MIT
#include "fling/opt/solve_start.hpp"

#include "fling/core/error.hpp"
#include "fling/opt/linearization.hpp"
#include "fling/opt/spline/decision_map.hpp"

namespace fling {

bool start_solve(const Problem& problem, const MatX& U0, SolveResult& result, IterationLog& log) {
  const DecisionMap map(problem);
  FLING_CHECK(U0.rows() == map.rows() && U0.cols() == map.cols(), "", map.is_spline() ? "knots" : "controls",
              std::to_string(U0.rows()) + "x" + std::to_string(U0.cols()), "expected ", map.rows(), " × ", map.cols());
  const auto t0 = Clock::now();
  const VecX v = map.flatten(U0);
  result.controls = map.controls(v);
  if (map.is_spline()) result.knots = U0;
  result.trajectory = simulate(problem, result.controls, true);
  log = IterationLog{};
  log.rollouts = 1;
  log.rollout_seconds = seconds_since(t0);
  if (!result.trajectory.ok()) {
    result.status = SolveStatus::initial_rollout_failed;
    log.seconds = log.rollout_seconds;
    result.log.push_back(log);
    return false;
  }
  result.objective =
      objective_value(problem, trajectory_ref(problem, result.trajectory, result.controls), &result.term_values);
  result.objective += map.spline_terms(v, &result.term_values);
  return true;
}

void finish_solve(const Problem& problem, int iteration, Clock::time_point start, SolveStatus status,
                  SolveResult& result, IterationLog& log, const std::function<void(const IterationLog&)>& on_iteration) {
  log.iteration = iteration;
  log.objective = result.objective;
  record_dynamics_residual(result.trajectory, log);
  const DecisionMap map(problem);
  const VecX dO_dU = total_gradient(problem, result.trajectory, result.controls);
  log.gradient_norm = (map.is_spline() ? map.gradient(map.flatten(result.knots), dO_dU) : dO_dU).norm();
  log.seconds = seconds_since(start);
  result.log.push_back(log);
  if (on_iteration) on_iteration(log);
  result.status = status;
}

}  // namespace fling
