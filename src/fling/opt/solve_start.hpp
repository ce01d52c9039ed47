// SPDX-License-Identifier: MIT
#pragma once
#include "fling/opt/problem.hpp"
#include "fling/opt/solve_result.hpp"

namespace fling {

/// The common start of every single-shooting solver: checks U0's shape (InputError), runs the initial
/// rollout keeping its step data, and fills result (controls, trajectory, objective, term values) and the
/// rollout fields of `log`. Returns false — with status initial_rollout_failed and the log entry recorded —
/// when that rollout fails.
bool start_solve(const Problem& problem, const MatX& U0, SolveResult& result, IterationLog& log);

}  // namespace fling
