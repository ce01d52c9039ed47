// SPDX-License-Identifier: MIT
#pragma once
#include <functional>

#include "fling/core/stopwatch.hpp"
#include "fling/opt/problem.hpp"
#include "fling/opt/solve_result.hpp"

namespace fling {

/// The common start of every single-shooting solver: checks U0's shape (InputError; with spline controls U0
/// is the knots K0, m × n_c, and result gets them and the spline terms' values after the per-step ones), runs the initial
/// rollout keeping its step data, and fills result (controls, trajectory, objective, term values) and the
/// rollout fields of `log`. Returns false — with status initial_rollout_failed and the log entry recorded —
/// when that rollout fails.
bool start_solve(const Problem& problem, const MatX& U0, SolveResult& result, IterationLog& log);

/// The common end of a single-shooting solver that stops right after an accepted step (its decrease of O
/// below tolerance: converged_objective, or a stall): completes `log` for the accepted iterate (its
/// iteration number, objective, dynamics residual, gradient norm and time since `start`), records and
/// reports it, and sets the status.
void finish_solve(const Problem& problem, int iteration, Clock::time_point start, SolveStatus status,
                  SolveResult& result, IterationLog& log, const std::function<void(const IterationLog&)>& on_iteration);

}  // namespace fling
