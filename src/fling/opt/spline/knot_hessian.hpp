// SPDX-License-Identifier: MIT
#pragma once
/// Newton's Hessians in the knots K (U = B K + F, docs/derivatives.md "Control splines") without any matrix
/// of size (n·n_c)²: the sensitivities are pulled back to the knots first, S_K = S (B⊗I), B with ≤ 4
/// nonzeros per row, so with the knots fixed (m·n_c decision variables) the cost per iteration is linear in
/// the number of steps n (#19; pulling back H_U = Sᵀ(…)S afterwards was quadratic, (n·n_c)²·|rows|).
///
///   H_GN,K = S_Kᵀ O_XX S_K + S_Kᵀ O_XU (B⊗I) + (B⊗I)ᵀ O_UX S_K + (B⊗I)ᵀ O_UU (B⊗I),
///   H_K    = H_GN,K + Σ_i [S_K,iᵀ T_i S_K,i + S_K,iᵀ D_i^{xu} P_i + P_iᵀ (D_i^{xu})ᵀ S_K,i + P_iᵀ D_i^{uu} P_i],
///
/// P_i = B_i ⊗ I (row i of B: the ≤ 4 knots that move u_i) and S_K,i = dx_{i+1}/dK, which solves
/// A_i S_K,i = −∂g_i/∂u_i P_i − Σ_l B_l S_K,i−l (Eq. 9 in the knots' columns, forward over the steps).
/// The spline terms' own Hessian is not included (DecisionMap adds it).
#include <vector>

#include "fling/opt/gauss_newton.hpp"
#include "fling/opt/linearization.hpp"
#include "fling/opt/objective_derivatives.hpp"
#include "fling/opt/spline/spline_samples.hpp"

namespace fling {

/// H_GN,K from the rows `rows` of S (S_rows = sensitivity_rows(…, rows), |rows| × n·n_c; rows from
/// hessian_state_rows(d)). m·n_c square, symmetric. Equals (B⊗I)ᵀ gauss_newton_hessian(S_rows, rows, d) (B⊗I).
MatX knot_gauss_newton_hessian(const SplineSamples& map, const MatX& S_rows, const std::vector<int>& rows,
                               const ObjectiveDerivatives& d);

/// The same from P = Qᵀ S_rows (sensitivity_combinations(…, c.rows, c.basis), r × n·n_c): (B⊗I)ᵀ
/// gauss_newton_hessian(P, c, d) (B⊗I).
MatX knot_gauss_newton_hessian(const SplineSamples& map, const MatX& P, const ObjectiveCurvature& c,
                               const ObjectiveDerivatives& d);

struct KnotHessians {
  MatX gauss_newton;  ///< H_GN,K
  MatX full;          ///< H_K = H_GN,K + the tensor terms (may be indefinite)
};

/// Both Hessians in the knots by one forward pass of S_K (keeping only the last k block rows: memory
/// O(k·#x·m·n_c)) that accumulates the tensor terms step by step. Requires a complete rollout of U that kept
/// its step data, its linearization, `d` with the objective's Hessian blocks and the adjoint `lambdas`.
KnotHessians knot_newton_hessians(const Problem& problem, Trajectory& traj, const MatX& U,
                                  const TrajectoryLinearization& lin, const ObjectiveDerivatives& d,
                                  const std::vector<VecX>& lambdas, const SplineSamples& map);

}  // namespace fling
