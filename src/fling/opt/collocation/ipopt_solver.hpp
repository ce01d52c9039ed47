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

/// A proximal (Levenberg–Marquardt) term ρσI on every variable of the Hessian of the Lagrangian handed to
/// Ipopt: it shortens the step, not the problem (the KKT conditions, hence the solution, are those without
/// it). Ipopt has no trust region, and with the Gauss–Newton Hessian of a long rod whip the full SQP step
/// leaves the dynamics' region of linearity (docs/collocation.md); ρ adapts after every iteration
/// (next_proximal_weight). With it on, MUMPS pivots for stability (mumps_pivtol 1e-2, before the caller's
/// options) so that Ipopt's own inertia correction, which otherwise fires spuriously, stays off.
struct IpoptProximal {
  double initial = 0;      ///< ρ at the start; 0: off
  double decrease = 0.5;   ///< factor after a good step: α = 1 and max|g| ≤ max(previous max|g|, violation·f_ref)
  double increase = 3;     ///< factor after any other step
  double minimum = 1e-8;   ///< a smaller ρ becomes 0; an increase restarts from here
  double violation = 1;    ///< the tolerated max|g| growth, in units of the model's force scale f_ref
};

/// ρ for the next iteration after a step of length alpha that moved max|g| (N) from previous_violation to
/// violation.
double next_proximal_weight(const IpoptProximal& p, double rho, double alpha, double violation,
                            double previous_violation, double force_scale);

struct IpoptSolverOptions {
  int max_iterations = 500;  ///< Ipopt's max_iter
  /// The Hessian of the Lagrangian handed to Ipopt (unless hessian_approximation = limited-memory is set,
  /// then Ipopt builds its own and never asks): Gauss–Newton (the paper's) or exact.
  CollocationHessian hessian = CollocationHessian::gauss_newton;
  /// Divide g by the model's force scale (StepModel::force_scale, N) through Ipopt's user scaling: the
  /// constraints become dimensionless and of order one. Off: Ipopt's own gradient-based scaling.
  bool scale_by_force = true;
  IpoptProximal proximal;  ///< off by default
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
