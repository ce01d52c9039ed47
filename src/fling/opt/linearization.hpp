// SPDX-License-Identifier: MIT
#pragma once
/// The per-step blocks of the dynamics constraints g_i(x_{i+1}, x_i, …, x_{i+1−k}, u_i) = 0 along one
/// rollout, which every solver consumes (Newton's sensitivities here, DDP's f_x, f_u later):
///   ∂g_i/∂x_{i+1}      the step's own factorization of the exact matrix at its solution (kept by the
///                       rollout, never refactored: Trajectory::data[i].factor);
///   ∂g_i/∂x_{i+1−l}    = B_l = (c_l/h²) M + (b_l/h) D, constant (l = 1…k; StepModel::add_lag_block_times),
///                       diagonal without viscous damping D; with strain-rate damping plus ∂∇Ψ/∂x_{i+1−l},
///                       which depends on step i's states and is not symmetric (the adjoint takes B_lᵀ);
///   ∂g_i/∂u_i          dense #x × n_c, through the coupling and the kinematics.
#include <vector>

#include "fling/opt/problem.hpp"

namespace fling {

struct TrajectoryLinearization {
  std::vector<MatX> dg_du;  ///< per step i = 0…n−1: ∂g_i/∂u_i, #x × n_c
};

/// Requires a rollout made with keep_step_data (every step's exact factor at its solution).
TrajectoryLinearization linearize(const Problem& problem, const Trajectory& traj, const MatX& U);

/// dO/dU (Eq. 8) by the adjoint (backward) pass: A_j λ_j = −∂O/∂x_{j+1} − Σ_l B_l λ_{j+l} for
/// j = n−1…0, then dO/du_i = ∂O/∂u_i + (∂g_i/∂u_i)ᵀ λ_i. n·n_c. The λ_j are the multipliers of
/// L = O + Σ_j λ_jᵀ g_j that make ∂L/∂X = 0; with `lambdas`, they are returned there (n vectors of #x),
/// for the exact Hessian's tensor terms (full_newton_hessian.hpp).
VecX adjoint_gradient(const Problem& problem, Trajectory& traj, const TrajectoryLinearization& lin,
                      const VecX& dO_dX, const VecX& dO_dU, std::vector<VecX>* lambdas = nullptr);

/// dO/dU at (traj, U) from scratch: the objective's partials, the linearization and the adjoint pass.
/// Requires a rollout that kept its step data.
VecX total_gradient(const Problem& problem, Trajectory& traj, const MatX& U);

/// Rows of S for the given global state rows (each row r: x_{k}'s coordinate, r = (k−1)·#x + c), by one
/// multi right-hand-side adjoint pass: row r of S is the adjoint gradient of O = x_r. When the objective's
/// state Hessian touches few rows (targets at a few steps), this is all Gauss–Newton needs, at a fraction
/// of the cost of the whole S. |rows| × n·n_c.
MatX sensitivity_rows(const Problem& problem, Trajectory& traj, const TrajectoryLinearization& lin,
                      const std::vector<int>& rows);

/// Wᵀ S_rows for W (|rows| × r, row i weighting state row rows[i]): the sensitivities of the r combinations
/// Wᵀ X_rows, by one adjoint pass with r right-hand sides (column c of W is ∂(w_cᵀ X_rows)/∂X_rows). When
/// the objective's curvature has low rank on its rows (a node set's mean: rank 3 on 3·#nodes rows), this is
/// what Gauss–Newton needs at |rows|/r times less than sensitivity_rows (gauss_newton.hpp,
/// ObjectiveCurvature). r × n·n_c; W = I gives sensitivity_rows.
MatX sensitivity_combinations(const Problem& problem, Trajectory& traj, const TrajectoryLinearization& lin,
                              const std::vector<int>& rows, const MatX& W);

/// The sensitivity matrix S = dX/dU = −(∂g/∂X)⁻¹ ∂g/∂U (Eq. 9), dense n·#x × n·n_c, block lower
/// triangular, by forward substitution over the steps with each step's kept factor.
MatX sensitivity_matrix(const Problem& problem, Trajectory& traj, const TrajectoryLinearization& lin);

}  // namespace fling
