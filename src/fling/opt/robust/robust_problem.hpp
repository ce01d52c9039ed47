// SPDX-License-Identifier: MIT
#pragma once
/// A robust trajectory-optimization problem (issue 20): several model variants — each a full Problem with its
/// own step model, start and task terms — driven by the same controls U, and the terms that read only U
/// (joint regularizers, soft limits) once:
///   O(U) = A_v[T_v(U)] + R(U),  A = mean, or the smooth maximum (1/β) log((1/V) Σ_v exp(β T_v)),
/// so that with one variant O is the plain objective. dO/dU = Σ_v w_v dT_v/dU + dR/dU with w_v = 1/V (mean) or
/// the softmax weights; every variant's rollout and adjoint run in parallel (OpenMP).
#include <string>
#include <vector>

#include "fling/opt/problem.hpp"

namespace fling {

enum class RobustAggregate { mean, smooth_max };

struct RobustProblem {
  std::vector<Problem> variants;          ///< task terms only; the same n, n_c and robot points
  std::vector<std::string> variant_names;  ///< parallel to variants
  /// The terms that read only the controls (may have none), evaluated once on variants[0]'s trajectory.
  Problem control_terms;
  RobustAggregate aggregate = RobustAggregate::mean;
  double sharpness = 10;  ///< β of the smooth maximum, > 0

  int num_steps() const { return variants.front().num_steps; }
  int num_controls() const { return variants.front().num_controls(); }
};

/// Every variant's rollout at U and the objective's parts.
struct RobustEvaluation {
  bool ok = false;
  int failed_variant = -1;
  std::vector<Trajectory> trajectories;  ///< per variant
  VecX task_values;                      ///< T_v
  VecX weights;                          ///< w_v = ∂A/∂T_v
  double controls_value = 0;             ///< R
  double objective = 0;                  ///< A + R
};
RobustEvaluation robust_evaluate(const RobustProblem& problem, const MatX& U, bool keep_step_data);
/// Gives an evaluation made without step data every variant's (keep_step_data), for the derivatives: false
/// (and e.ok false, e.failed_variant set) when some variant's step matrix is not positive definite.
bool keep_step_data(const RobustProblem& problem, const MatX& U, RobustEvaluation& e);

/// dO/dU (n·n_c) and, with `hessian`, the Gauss–Newton Hessian Σ_v w_v H_v + H_R (+ for the smooth maximum
/// β (Σ_v w_v g_v g_vᵀ − ḡḡᵀ), the curvature of the aggregate itself, positive semi-definite). Requires an
/// evaluation that kept its step data.
struct RobustDerivatives {
  VecX gradient;
  MatX hessian;
};
RobustDerivatives robust_derivatives(const RobustProblem& problem, RobustEvaluation& evaluation, const MatX& U,
                                     bool hessian);

}  // namespace fling
