// SPDX-License-Identifier: MIT
#pragma once
/// Stagewise trajectory optimization (Section IV, Algorithm 2) for implicit, higher-order dynamics: the
/// augmented state of Eq. 28 (stage_layout.hpp), transition derivatives by the implicit function theorem
/// (Eq. 30, from each step's kept factorization: f_u = −(∂g/∂x')⁻¹ ∂g/∂u, ∂x'/∂x_{i+1−l} = −(∂g/∂x')⁻¹ B_l),
/// the backward pass of Eqs. 19 and 22, and the forward pass with feedback (Eq. 32) and backtracking on α.
/// Two variants: iLQR drops the tensor terms V'_x·f_xx, f_ux, f_uu of Eq. 19 (Gauss–Newton in stages); DDP
/// keeps them, through the implicit function theorem (implicit_transition_curvature in stage_transition.hpp),
/// from its first full step on and in every sweep where they keep each Q_uu + λI positive definite (else
/// that iteration's sweep is iLQR's at the same λ, as Newton's hybrid Hessian).
#include <functional>
#include <string>

#include "fling/opt/problem.hpp"
#include "fling/opt/solve_result.hpp"

namespace fling {

struct IlqrOptions {
  bool second_order = false;  ///< DDP: include the tensor terms of Eq. 19 (else iLQR)
  int max_iterations = 100;
  /// converged when a full step with λ ≤ the initial λ decreased O by ≤ this·|O|, or when kStallWindow
  /// steps in a row did, whatever their λ and α (objective_stalled, line_search.hpp)
  double relative_decrease = 1e-9;
  double gradient_tolerance = 1e-9;  ///< converged when ‖dO/dU‖₂ ≤ this (adjoint gradient, as Newton's)
  int max_line_search = 30;          ///< halvings of α
  double armijo = 1e-4;              ///< accept when the actual decrease ≥ armijo × the expected one
  /// λ added to Q_uu. Fixed (the paper's; Fig. 5 sweeps it) or adaptive (Levenberg–Marquardt style): after
  /// a full step (α = 1) Nielsen's gain-ratio update, λ · max(1/3, 1 − (2ρ − 1)³) with ρ = actual / predicted
  /// decrease; × lambda_factor after a step that needed α ≤ 1/4 (the model overshot), when even the iLQR
  /// sweep's Q_uu + λI is not positive definite, or when the line search fails; within [lambda_min,
  /// lambda_max]. While λ can grow, the line search stops at α = 1/64 (a
  /// larger λ changes the step and its gains; a tiny α only shortens it).
  double lambda = 1e-6;
  bool adaptive = true;
  double lambda_factor = 10.0;
  double lambda_min = 1e-9;
  double lambda_max = 1e10;
  /// s; > 0: stop (SolveStatus::time_limit) before an iteration that would pass it (out_of_time); 0: none.
  double time_limit = 0;
  void validate(const std::string& where = "solver") const;
};

/// iLQR or, with options.second_order, DDP.
/// With hooks.resume, U0 is the checkpoint's iterate and the solve continues from its state and log.
SolveResult solve_ilqr(const Problem& problem, const MatX& U0, const IlqrOptions& options = {},
                       const std::function<void(const IterationLog&)>& on_iteration = {},
                       const SolveHooks& hooks = {});

/// A time-varying linear feedback law around a trajectory (the DDP/iLQR backward pass's): at step i, with z_i
/// the augmented state of Eq. 28 (x_i … x_{i−p_i+1}, u_{i−1} … u_{i−q_i}) as measured,
///   u_i = ū_i + K_i (z_i − z̄_i).
struct FeedbackLaw {
  MatX controls;               ///< ū (n × n_c)
  std::vector<VecX> nominal;   ///< z̄_i
  std::vector<MatX> gains;     ///< K_i (n_c × #z_i)
  std::vector<int> state_blocks, control_blocks;  ///< p_i, q_i of z_i (i = 0 … n−1)
  double lambda = 0;           ///< the λ the backward pass needed (Q_uu + λI)
  bool second_order = false;   ///< with DDP's tensor terms
};

/// The backward pass of iLQR (DDP with options.second_order) at U, without a step: the law that keeps the
/// plant near U's trajectory. λ starts at options.lambda and grows until Q_uu + λI is positive definite in
/// every stage. InputError when U's rollout fails or no λ works, or for spline controls.
FeedbackLaw feedback_gains(const Problem& problem, const MatX& U, const IlqrOptions& options = {});

}  // namespace fling
