// SPDX-License-Identifier: MIT
#pragma once
/// The exact Hessian of the reduced objective O(U) = O(X(U), U) (Eq. 10), as Gauss–Newton (Eq. 11) plus the
/// tensor terms weighted by the adjoint. Derivation (docs/derivatives.md): with L = O + Σ_i λ_iᵀ g_i and the λ_i
/// of adjoint_gradient (so ∂L/∂X = 0 and g = 0 along the rollout), d²O/dU² = Zᵀ ∇²L Z with Z = [S; I]. The
/// step residual g_i = M ẍ_{i+1} + ∇W(x_{i+1}, a(u_i)) is linear in the lagged states x_i … x_{i+1−k}, so
/// λ_iᵀ g_i has second derivatives only in (x_{i+1}, u_i) (strain-rate damping adds the lags' C_i^l =
/// ∂²/∂x_{i+1}∂x_{i+1−l} and O_i^l = ∂²/∂x_{i+1−l}², giving S_iᵀC_i^l S_{i−l} + its transpose + S_{i−l}ᵀO_i^l S_{i−l}):
///   T_i      = ∂²(λ_iᵀg_i)/∂x_{i+1}²     = d/dε ∇²W(x_{i+1} + ελ_i, a_i)   (assemble_hessian_directional),
///   D_i^{xu} = ∂²(λ_iᵀg_i)/∂x_{i+1}∂u_i  (ControlDerivativesData::d2g_xu),
///   D_i^{uu} = ∂²(λ_iᵀg_i)/∂u_i²         (ControlDerivativesData::d2g_uu, with the kinematics' ∂²a/∂u²).
/// Hence
///   H = H_GN + Σ_i [S_iᵀ T_i S_i + S_iᵀ D_i^{xu} E_i + E_iᵀ (D_i^{xu})ᵀ S_i + E_iᵀ D_i^{uu} E_i],
/// S_i the block row of S for x_{i+1} (#x × n·n_c; only its first (i+1)·n_c columns are nonzero) and E_i the
/// n_c × n·n_c selector of u_i. H may be indefinite.
#include <vector>

#include "fling/opt/objective_derivatives.hpp"

#include "fling/physics/assembly.hpp"
#include "fling/robot/robot_points.hpp"
#include "fling/sim/control_derivatives.hpp"

namespace fling {

/// The second derivatives of λ_iᵀ g_i at one step i: T_i (the Hessian's pattern), D_i^{xu} and D_i^{uu}
/// (data.d2g_xu, data.d2g_uu), with the scratch reused over the steps. Requires a complete rollout of U.
struct StepTensorTerms {
  StepTensorTerms(const Problem& problem, const Trajectory& traj, const MatX& U);
  /// T, data.d2g_xu and data.d2g_uu of step i for the adjoint λ_i.
  void evaluate(int i, const VecX& lambda);

  const Problem& problem;
  const Trajectory& traj;
  const MatX& U;
  RobotPointsData points_data;
  ControlDerivativesData data;
  SpMat T;
  /// With strain-rate damping (whose ∇Ψ is nonlinear in the lags), per lag l = 1…k: ∂²(λᵀg_i)/∂x_{i+1}∂x_{i+1−l}
  /// and ∂²(λᵀg_i)/∂x_{i+1−l}² (StepModel::add_strain_rate_tensor_terms); empty without it.
  std::vector<SpMat> cross, own;
  AssemblyScratch scratch;
};

/// Σ_i [S_iᵀ T_i S_i + S_iᵀ D_i^{xu} E_i + E_iᵀ (D_i^{xu})ᵀ S_i + E_iᵀ D_i^{uu} E_i]: the tensor terms of Eq. 10,
/// n·n_c square, symmetric. Requires a complete rollout of U (traj.states x_0 … x_n).
/// @param U n × n_c, the controls of `traj`
/// @param S the sensitivity matrix (sensitivity_matrix), n·#x × n·n_c
/// @param lambdas the adjoint of every step (adjoint_gradient's `lambdas`), n vectors of #x
MatX adjoint_tensor_terms(const Problem& problem, const Trajectory& traj, const MatX& U, const MatX& S,
                          const std::vector<VecX>& lambdas);

/// The exact Hessian d²O/dU² = gauss_newton_hessian(S, d) + adjoint_tensor_terms(…). n·n_c square, symmetric.
/// Same requirements as adjoint_tensor_terms; `d` must hold the objective's Hessian blocks.
MatX full_newton_hessian(const Problem& problem, const Trajectory& traj, const MatX& U, const MatX& S,
                         const ObjectiveDerivatives& d, const std::vector<VecX>& lambdas);

}  // namespace fling
