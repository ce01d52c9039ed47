// SPDX-License-Identifier: MIT
#pragma once
/// Levenberg–Marquardt on a least-squares cost C(φ) = ½‖r(φ)‖² with box bounds (projected steps): the
/// Gauss–Newton step (JᵀJ + λ·diag(JᵀJ)) δ = −Jᵀr, λ by Nielsen's gain-ratio rule. The caller supplies r and
/// its exact Jacobian J = ∂r/∂φ; a failed evaluation (a rollout that does not converge) rejects the step.
#include <functional>
#include <string>
#include <vector>

#include "fling/core/types.hpp"

namespace fling {

struct LmOptions {
  int max_iterations = 50;
  double initial_lambda = 1e-3;   ///< relative to diag(JᵀJ)
  double step_tolerance = 1e-10;  ///< converged when an accepted step has max|δ| ≤ this (φ units)
  double cost_tolerance = 1e-14;  ///< … or lowers C by less than this relative to C
  double gradient_tolerance = 1e-12;  ///< … or max|Jᵀr| ≤ this · max(C, tiny)^½ · max‖J col‖
  void validate() const;
};

struct LmIteration {
  int iteration = 0;
  double cost = 0;      ///< C after the iteration
  double lambda = 0;
  double step = 0;      ///< max|δ| of the accepted step (0 when none)
  int evaluations = 0;  ///< evaluations this iteration (rejected trials included)
};

struct LmResult {
  VecX phi;  ///< the best point
  VecX r;    ///< r at phi
  MatX J;    ///< J at phi
  double cost = 0;
  int iterations = 0;
  int evaluations = 0;
  std::string status;  ///< "converged", "max_iterations", "failed_start", "no_progress"
  std::vector<LmIteration> log;
  bool converged() const { return status == "converged"; }
};

/// f(φ, r, J) returns false when it cannot evaluate at φ; on_iteration gets each iteration and its φ. @param lower, upper bounds on φ (±inf for none)
LmResult levenberg_marquardt(const std::function<bool(const VecX& phi, VecX& r, MatX& J)>& f, const VecX& phi0,
                             const VecX& lower, const VecX& upper, const LmOptions& options = {},
                             const std::function<void(const LmIteration&, const VecX& phi)>& on_iteration = {});

}  // namespace fling
