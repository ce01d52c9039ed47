// SPDX-License-Identifier: MIT
#include "fling/opt/solve_start.hpp"

#include "fling/core/error.hpp"
#include "fling/opt/linearization.hpp"

namespace fling {

bool start_solve(const Problem& problem, const MatX& U0, SolveResult& result, IterationLog& log) {
  FLING_CHECK(U0.rows() == problem.num_steps && U0.cols() == problem.num_controls(), "", "controls",
              std::to_string(U0.rows()) + "x" + std::to_string(U0.cols()), "expected ", problem.num_steps, " × ",
              problem.num_controls());
  const auto t0 = Clock::now();
  result.controls = U0;
  result.trajectory = simulate(problem, U0, true);
  log = IterationLog{};
  log.rollouts = 1;
  log.rollout_seconds = seconds_since(t0);
  if (!result.trajectory.ok()) {
    result.status = SolveStatus::initial_rollout_failed;
    log.seconds = log.rollout_seconds;
    result.log.push_back(log);
    return false;
  }
  result.objective = objective_value(problem, trajectory_ref(problem, result.trajectory, U0), &result.term_values);
  return true;
}

void finish_solve(const Problem& problem, int iteration, Clock::time_point start, SolveStatus status,
                  SolveResult& result, IterationLog& log, const std::function<void(const IterationLog&)>& on_iteration) {
  log.iteration = iteration;
  log.objective = result.objective;
  record_dynamics_residual(result.trajectory, log);
  log.gradient_norm = total_gradient(problem, result.trajectory, result.controls).norm();
  log.seconds = seconds_since(start);
  result.log.push_back(log);
  if (on_iteration) on_iteration(log);
  result.status = status;
}

}  // namespace fling
