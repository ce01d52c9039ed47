// SPDX-License-Identifier: MIT
#pragma once
/// Direct collocation with Ipopt (the paper's Section VII, Fig. 9): the transcription of collocation_problem.hpp
/// handed to Ipopt's interior-point method through its C++ interface (TNLP). The Hessian of the Lagrangian
/// is the Gauss–Newton one (objective curvature only) or Ipopt's limited-memory quasi-Newton
/// (hessian_approximation = limited-memory). The initial guess is the rollout of U0. The final controls are
/// re-simulated by single shooting, so the returned trajectory is a true rollout; how far it ends from
/// Ipopt's own states is reported. Only this target (fling_ipopt) sees Ipopt's headers.
#include <functional>
#include <string>
#include <vector>

#include "fling/opt/collocation/collocation_problem.hpp"
#include "fling/opt/problem.hpp"
#include "fling/opt/solve_result.hpp"

namespace fling {

/// One Ipopt option as text (its type is Ipopt's registered one), with where it came from for errors.
struct IpoptOption {
  std::string name;
  std::string value;
  std::string file;   ///< the scene file, or empty (the command line)
  std::string field;  ///< e.g. "/solver/ipopt/tol" or "--ipopt-option"
};

struct IpoptSolverOptions {
  int max_iterations = 500;  ///< Ipopt's max_iter
  /// The Hessian of the Lagrangian handed to Ipopt (unless hessian_approximation = limited-memory is set,
  /// then Ipopt builds its own and never asks): Gauss–Newton (the paper's) or exact.
  CollocationHessian hessian = CollocationHessian::gauss_newton;
  /// Divide g by the model's force scale (StepModel::force_scale, N) through Ipopt's user scaling: the
  /// constraints become dimensionless and of order one. Off: Ipopt's own gradient-based scaling.
  bool scale_by_force = true;
  /// Our defaults for Ipopt (tol 1e-9, constr_viol_tol 1e-9 N, mu_strategy adaptive, print_level 0, sb yes),
  /// then these in order: later entries win. Any Ipopt option; unknown names and ill-typed or out-of-range
  /// values are InputErrors naming file, field and value.
  std::vector<IpoptOption> options;
};

/// Throws InputError for the first option Ipopt does not know or whose value it rejects.
void validate_ipopt_options(const std::vector<IpoptOption>& options);

struct IpoptResult {
  /// status, the final controls and their single-shooting rollout, the rollout's objective and terms, and
  /// one log entry per Ipopt iteration (objective and violation of Ipopt's own iterate).
  SolveResult solve;
  std::string ipopt_status;         ///< Ipopt's SolverReturn, e.g. "SUCCESS", "MAXITER_EXCEEDED"
  double collocation_objective = 0;  ///< O at Ipopt's final (X, U)
  double final_violation = 0;        ///< max |g| at Ipopt's final (X, U), N
  std::vector<VecX> collocation_states;  ///< Ipopt's final x_0 … x_n
  /// max over steps and nodes of ‖x_k(rollout) − x_k(Ipopt)‖ (m); +inf when the rollout failed.
  double rollout_state_distance = 0;
};

/// Minimizes the problem's objective over (X, U) subject to the dynamics, from U0 (n × n_c) and its rollout.
/// Ipopt's status maps to SolveStatus (SUCCESS → converged_gradient, an acceptable point →
/// converged_acceptable, MAXITER/CPUTIME → max_iterations, RESTORATION_FAILURE → line_search_failed,
/// LOCAL_INFEASIBILITY → infeasible, everything else → solver_error); the final iterate is always kept.
IpoptResult solve_ipopt(const Problem& problem, const MatX& U0, const IpoptSolverOptions& options = {},
                        const std::function<void(const IterationLog&)>& on_iteration = {});

}  // namespace fling
