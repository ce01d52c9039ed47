// SPDX-License-Identifier: MIT
#pragma once
/// Newton's method (Gauss–Newton, Levenberg–Marquardt λ, backtracking line search: Algorithm 1) on a robust
/// problem: every candidate rolls out every variant. The same options and λ schedule as solve_newton
/// (NewtonSolverOptions; only its Gauss–Newton Hessian: the robust Hessian's tensor terms are not implemented).
#include <functional>

#include "fling/opt/newton_solver.hpp"
#include "fling/opt/robust/robust_problem.hpp"

namespace fling {

/// The best iterate always; its trajectory is variants[0]'s, term_values are the variants' T_v then R.
/// With hooks.resume, U0 is the checkpoint's iterate and the solve continues from its λ and log (the same
/// iterates, bit for bit); hooks.on_iterate sees every accepted iterate with the λ the next iteration starts from.
SolveResult solve_robust_newton(const RobustProblem& problem, const MatX& U0, const NewtonSolverOptions& options = {},
                                const std::function<void(const IterationLog&)>& on_iteration = {},
                                const SolveHooks& hooks = {});

}  // namespace fling
