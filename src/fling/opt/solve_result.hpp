// SPDX-License-Identifier: MIT
#pragma once
/// What every trajectory-optimization solver returns (Ceres-style summary): a status, the best iterate
/// (always kept, also when stopped early), and a per-iteration log.
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "fling/sim/rollout.hpp"

namespace fling {

enum class SolveStatus {
  converged_objective,  ///< relative objective decrease below tolerance
  converged_gradient,   ///< gradient norm below tolerance
  max_iterations,
  line_search_failed,   ///< no candidate along the direction decreased the objective
  initial_rollout_failed,
  converged_acceptable,  ///< Ipopt: stopped at its "acceptable" (looser) tolerances
  infeasible,            ///< Ipopt: converged to a point of locally minimal constraint violation
  solver_error,          ///< Ipopt: a numerical or internal failure (its own status says which)
  interrupted,           ///< stop_requested() (core/interrupt.hpp), e.g. Ctrl-C: the best iterate so far
  time_limit,            ///< the options' time_limit left no room for another iteration (a control tick's budget)
};
std::string_view to_string(SolveStatus status);
/// The status named by to_string; InputError naming `file`, `field` and the text otherwise.
SolveStatus parse_solve_status(const std::string& text, const std::string& file, const std::string& field);
bool is_converged(SolveStatus status);

struct IterationLog {
  int iteration = 0;
  double objective = 0;
  double gradient_norm = 0;  ///< ‖dO/dU‖₂ at the iterate
  double lambda = 0;         ///< regularization added to the Hessian (or Q_uu) this iteration
  double alpha = 0;          ///< accepted step length
  bool exact_hessian = false;  ///< the step used the exact Hessian (Newton: Eq. 10; DDP: its tensor terms)
  int rollouts = 0;          ///< forward simulations this iteration (line-search candidates)
  /// The dynamics at the iterate: max |g| and ‖g‖₂ over every step (N). A rollout (Newton, DDP) meets
  /// them to its step tolerance at every iterate; collocation (Ipopt) only at convergence.
  double constraint_violation = 0, constraint_violation_norm = 0;
  double dual_infeasibility = 0;  ///< Ipopt: its dual infeasibility (scaled, max norm); 0 for the others
  double seconds = 0;        ///< since the solve started
  /// This iteration's split. iLQR/DDP: derivative_seconds includes transition_seconds (f_z, f_u of every
  /// stage, Eq. 30), solve_seconds is the backward pass, rollout_seconds the forward passes.
  double rollout_seconds = 0, derivative_seconds = 0, solve_seconds = 0;
  double transition_seconds = 0;
};

/// A solve's time budget (time_limit > 0, s): no further iteration starts once the time since the solve started
/// plus the last iteration's duration would pass it (a control tick's compute budget).
bool out_of_time(double time_limit, const std::vector<IterationLog>& log, double seconds_now);

/// log.constraint_violation(_norm) of a rollout: from each kept step's g, else from the steps' ‖g‖₂ (then
/// the max is the largest step norm, a bound).
void record_dynamics_residual(const Trajectory& traj, IterationLog& log);

struct SolveResult {
  SolveStatus status = SolveStatus::max_iterations;
  MatX controls;          ///< the best U found (n × n_c)
  MatX knots;             ///< spline controls (Problem::spline): the best knots K (m × n_c), controls = B K + F
  Trajectory trajectory;  ///< its rollout
  double objective = 0;
  std::vector<double> term_values;  ///< per objective term, at the best U
  std::vector<IterationLog> log;    ///< iteration 0 is the initial guess
  /// DDP/iLQR only: the feedback gains K_i (n_c × #z, z the augmented state of Eq. 28) of the last backward
  /// pass — a local feedback controller around the returned trajectory, ū_i = u_i + K_i (z̄_i − z_i).
  std::vector<MatX> feedback_gains;
  int iterations() const { return log.empty() ? 0 : log.back().iteration; }
};

/// A single-shooting solver's own state at the start of an iteration: with the iterate (controls, or a
/// spline's knots) all it needs to continue exactly as if it had not stopped.
struct SolverState {
  int iteration = 0;
  double lambda = 0;            ///< the λ its next step starts from
  bool exact_terms = false;     ///< Newton: the exact Hessian's tensor terms are on; DDP: its tensor terms are
  bool full_step_seen = false;  ///< DDP: a full step has been accepted (its tensor terms may start)
  /// Newton, adaptive Hessian: iterations left before the exact Hessian is tried again, and the wait the
  /// next rejection sets (both 0 while it is accepted).
  int exact_wait = 0, exact_backoff = 0;
};

/// Where a solve continues (a checkpoint): the state and the log so far, its last entry the iterate's own.
/// The iterate itself is the solver's initial guess.
struct SolveResume {
  SolverState state;
  std::vector<IterationLog> log;
};

/// Optional hooks of a single-shooting solve: continue from a checkpoint, and see the best iterate with the
/// solver's state after every iteration's log entry (to write a checkpoint).
struct SolveHooks {
  const SolveResume* resume = nullptr;
  std::function<void(const SolveResult& best, const SolverState& state)> on_iterate;
};

}  // namespace fling
