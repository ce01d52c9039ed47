// SPDX-License-Identifier: MIT
#pragma once
/// What the single-shooting solvers (Newton's Algorithm 1, iLQR/DDP's forward pass) share around a step:
/// the backtracking line search whose every candidate is a rollout, the λ of Levenberg–Marquardt on top of
/// it, and the test that a predicted decrease is only round-off.
#include <functional>

#include "fling/opt/problem.hpp"
#include "fling/opt/solve_result.hpp"

namespace fling {

/// A predicted decrease this small relative to O is round-off: a failing line search there is convergence.
constexpr double kRoundOffDecrease = 1e-12;

/// True when `predicted_decrease` (≥ 0 for a descent step) is at round-off level of `objective`.
bool at_round_off(double predicted_decrease, double objective);

/// Accepted steps in a row that each decrease O by at most the solver's relative_decrease before the objective
/// counts as stalled (objective_stalled).
constexpr int kStallWindow = 3;

/// True when the objective has stalled: the last kStallWindow accepted steps, the one that reached `objective`
/// among them, each decreased O by at most relative_decrease·|O| — whatever their λ and α. A single tiny
/// decrease of a damped or shortened step may only be a short step; three in a row say the solver no longer
/// moves O (DDP's tail on pendulum_hit_4 at λ ≈ 1e-5 > its initial λ, where the undamped-step test never
/// fired and the run ended at its iteration cap). `log` holds one entry per iterate before this one, the last for the
/// iterate the step left.
bool objective_stalled(const std::vector<IterationLog>& log, double objective, double relative_decrease);

/// Halvings of α in one line search: a few (down to α = 1/64) while the solver's λ can still grow — a larger
/// λ turns the step, a tiny α only shortens it — and `max_line_search` at its last attempt.
int line_search_halvings(bool last_attempt, int max_line_search);

/// λ between a floor and a ceiling (both may change between iterations, e.g. with the Hessian's scale).
struct Damping {
  double lambda = 0;
  double floor = 0;
  double ceiling = 0;

  /// λ ← max(floor, by·λ). False when that passes the ceiling (also for a NaN): no λ left to try.
  bool grow(double by);
  /// Whether growing by `by` would pass the ceiling: the attempt at this λ is the last.
  bool last_attempt(double by) const { return lambda * by > ceiling; }
};

/// One candidate of a line search: its controls, their rollout, and with spline controls (Problem::spline) its
/// knots (whose spline terms count in its objective).
struct Candidate {
  MatX controls;
  Trajectory trajectory;
  MatX knots;
};

struct LineSearchStep {
  bool accepted = false;
  double alpha = 0;               ///< the accepted step length
  double previous_objective = 0;  ///< O before the accepted step
  int rollouts = 0;               ///< candidates made
};

/// Makes the candidate at step length α; false when its rollout failed (the candidate is rejected).
using CandidateMaker = std::function<bool(double alpha, Candidate& candidate)>;
/// Makes an accepted candidate's rollout ready for the derivatives (its step data: keep_step_data); false
/// when that fails (the candidate is rejected after all). Rejected candidates never need it.
using CandidateKeeper = std::function<bool(Candidate& candidate)>;
/// The solver's sufficient-decrease test of a candidate at α with objective O(α).
using DecreaseTest = std::function<bool(double alpha, double objective)>;

/// Tries α = 1, ½, ¼, … (`halvings` candidates); the first candidate that `sufficient` accepts and `keep`
/// makes ready becomes result's iterate (controls, knots, trajectory, objective, term values). With `recycled`, the step data of
/// each rejected candidate and of the iterate an accepted one replaces go there, for `make`'s next rollouts
/// (RolloutOptions::recycled).
LineSearchStep backtracking_line_search(const Problem& problem, int halvings, const CandidateMaker& make,
                                        const DecreaseTest& sufficient, const CandidateKeeper& keep,
                                        SolveResult& result, std::vector<StepData>* recycled = nullptr);

/// The log entry of an accepted step (the iterate's own fields — objective, gradient — come later).
IterationLog accepted_step_log(double lambda, double alpha, bool exact_hessian, int rollouts, double solve_seconds,
                               double rollout_seconds);

}  // namespace fling
