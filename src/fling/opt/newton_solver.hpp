// SPDX-License-Identifier: MIT
#pragma once
/// The batch Newton method with implicit integration (Algorithm 1): Gauss–Newton (Eq. 11) or exact (Eq. 10)
/// Hessian through the sensitivity matrix, λI regularization, backtracking line search on α with a rollout
/// per candidate.
#include <functional>
#include <string>

#include "fling/opt/problem.hpp"
#include "fling/opt/solve_result.hpp"

namespace fling {

/// Which Hessian of O(U) the Newton step uses.
enum class NewtonHessian {
  gauss_newton,  ///< Eq. 11: drops the adjoint-weighted tensor terms; PSD when ∂²O is
  /// Eq. 10: the exact Hessian (full_newton_hessian.hpp), every iteration. It may be indefinite, which the λ
  /// schedule turns into a descent direction — but far from a minimum (large adjoint) its negative curvature
  /// can force λ ≫ 1 and a gradient-descent crawl; start it near a minimum, or use `hybrid`.
  full,
  /// The exact Hessian when it is positive definite with the current Levenberg–Marquardt λ added (the
  /// damping the step gets anyway), else Gauss–Newton for that iteration: Gauss–Newton's robustness far from
  /// the minimum, exact Newton's quadratic tail near it. Costs one extra dense Cholesky per iteration.
  hybrid,
  /// Gauss–Newton (only the rows of S its curvature needs: cheap) while its steps are long and gain; hybrid
  /// from the first accepted step with α ≤ 1/4 on — where Gauss–Newton's model has stopped predicting the
  /// objective (the cloth stalls at α = 1/256 without it) — or from the first that decreased O by less than
  /// 10⁻³ of it: Gauss–Newton's linear tail, where a residual leaves the tensor terms' curvature out of its
  /// model (docs/benchmarks.md).
  /// An exact Hessian found indefinite is not computed again for 1, 2, 4, then 4 iterations after each
  /// rejection in a row (it costs all of S and the tensor terms, several rollouts, to be dropped).
  adaptive,
};

struct NewtonSolverOptions {
  int max_iterations = 100;
  NewtonHessian hessian = NewtonHessian::gauss_newton;
  /// Converged when the accepted full, undamped step decreased O by less than this, relative:
  /// (O_prev − O) ≤ tol·|O_prev|, or when kStallWindow accepted steps in a row did (objective_stalled).
  double relative_decrease = 1e-9;
  /// Converged when ‖dO/dU‖₂ ≤ this.
  double gradient_tolerance = 1e-9;
  int max_line_search = 30;  ///< halvings of α
  double armijo = 1e-4;      ///< sufficient decrease: O(α) ≤ O + armijo·α·∇ᵀd
  /// λ schedule (Levenberg–Marquardt on top of the line search), relative to s, the mean |diagonal| of H:
  /// λ ÷ lambda_factor after a full step (0 once below lambda_min·s), × √lambda_factor after a half step,
  /// × lambda_factor after a step that needed α ≤ 1/4; × lambda_factor² and a new line search from the
  /// same iterate when none was accepted, up to lambda_max·s; × lambda_factor while the Cholesky of H + λI
  /// fails.
  double lambda_min = 1e-8;
  double lambda_max = 1e8;
  double lambda_factor = 10.0;
  /// s; > 0: stop (SolveStatus::time_limit) before an iteration that would pass it (out_of_time); 0: none.
  double time_limit = 0;
  /// Throws InputError naming the offending field.
  void validate(const std::string& where = "solver") const;
};

/// Minimizes the problem's objective over U from U0 (n × n_c) — with spline controls (Problem::spline) over
/// the knots from U0 = K0 (m × n_c), by the chain rule through U = B K + F. Every iterate is a converged rollout; a
/// candidate whose rollout fails is rejected like one that does not decrease O. The best iterate is
/// always returned. on_iteration is called after every iteration (and for the initial guess).
/// With hooks.resume, U0 is the checkpoint's iterate and the solve continues from its state and log.
SolveResult solve_newton(const Problem& problem, const MatX& U0, const NewtonSolverOptions& options = {},
                         const std::function<void(const IterationLog&)>& on_iteration = {},
                         const SolveHooks& hooks = {});

}  // namespace fling
