// SPDX-License-Identifier: MIT
#pragma once
/// Derivatives of the step residual g(x_{i+1}; x_i …, a) = M ẍ_{i+1} + ∇ₓW(x_{i+1}, a) with respect to the
/// controls u (joint values) of a robot that carries the anchors, a = a(u) (RobotPoints; the paper's
/// K(l, u), Eq. 3), chained through the kinematics:
///   ∂g/∂u          = A · J,                     A = ∂(∇ₓW)/∂a, J = ∂a/∂u;
///   ∂²(λᵀg)/∂u²    = Jᵀ [∂²(λᵀ∇ₓW)/∂a²] J + Σ_k (Aᵀλ)_k ∂²a_k/∂u²;
///   ∂²(λᵀg)/∂x∂u   = [∂²(λᵀ∇ₓW)/∂x∂a] J         (x = x_{i+1}).
/// The inertia M ẍ does not depend on u, so these are the whole u-dependence of g, and every mixed
/// derivative with an earlier state x_{i+1−j} is zero. These are the blocks the IFT sensitivities (Eq. 9)
/// and DDP's tensor terms (Eq. 19c–d) read; dense, since n_c ≤ 14 and the anchors are few.
///
/// Layering: this is the one place where sim depends on robot (sim → physics → …, sim → robot → core).
/// The chain needs both the step model and the kinematics, and it belongs with the step residual whose
/// derivative it is.
#include "fling/robot/robot_points.hpp"
#include "fling/sim/step_model.hpp"

namespace fling {

/// Everything the control derivatives write, allocated once per (StepModel, RobotPoints) pair and reused.
/// #x = #nodes·3, #a = 3·#points = #anchors·3, n_c = number of controls.
struct ControlDerivativesData {
  /// Throws InputError unless the robot carries exactly the system's anchors (#points = num_anchors).
  ControlDerivativesData(const StepModel& model, const RobotPoints& points);

  SpMat dgradw_da;  ///< A = ∂(∇ₓW)/∂a at (x, a(u)), #x × #a, the model's fixed pattern (N/m)
  MatX dg_du;       ///< ∂g/∂u = A J, #x × n_c (N per rad or N/m)
  VecX mu;          ///< Aᵀλ, #a: the weights of the kinematic second derivatives
  MatX d2w_aa;      ///< ∂²(λᵀ∇ₓW)/∂a², #a × #a
  MatX d2w_xa;      ///< ∂²(λᵀ∇ₓW)/∂x∂a, #x × #a
  MatX d2g_uu;      ///< ∂²(λᵀg)/∂u², n_c × n_c, symmetric
  MatX d2g_xu;      ///< ∂²(λᵀg)/∂x∂u, #x × n_c (rows index x_{i+1})
  MatX aa_du;       ///< scratch, #a × n_c
  AssemblyScratch scratch;
};

/// data.dgradw_da and data.dg_du at (x, u). Requires robot_points_forward and robot_points_jacobian at u
/// (so points_data.a = a(u) are the anchors of the step and points_data.da_du = ∂a/∂u).
/// @param x x_{i+1}, #nodes·3 (m); usually the step's converged state
void control_jacobian(const StepModel& model, const VecX& x, const RobotPointsData& points_data,
                      ControlDerivativesData& data);

/// data.mu, d2w_aa, d2w_xa, d2g_uu and d2g_xu for the vector λ. Requires control_jacobian at the same
/// (x, u) (it reuses data.dgradw_da).
/// @param lambda #nodes·3 (any unit; e.g. the adjoint of the step, or V'_x in DDP)
void control_second_derivatives(const StepModel& model, const RobotPoints& points, const VecX& x,
                                const VecX& lambda, RobotPointsData& points_data, ControlDerivativesData& data);

}  // namespace fling
