// SPDX-License-Identifier: MIT
#pragma once
#include <string>
#include <string_view>

#include "fling/physics/energy_term.hpp"
#include "fling/sim/linear_solver.hpp"

namespace fling {

/// Options of the per-step Newton solver (Ceres-style: plain struct, documented defaults, validate()).
struct NewtonOptions {
  /// Converged when ‖g‖₂ ≤ tolerance · f_ref, with f_ref = 9.81 m/s² · ‖m‖₂ (the norm of the nodes'
  /// weights in standard gravity: a force scale fixed by the model, whatever the scene's gravity).
  double tolerance = 1e-9;
  /// Also converged when the Newton step is below step_tolerance · (1 + ‖x‖∞) in every coordinate: x is then
  /// known to round-off, which stiff terms (clamps, tiny h) can keep ‖g‖ from showing.
  double step_tolerance = 1e-13;
  int max_iterations = 50;
  int max_line_search = 40;   ///< halvings of the step before the line search gives up
  double armijo = 1e-4;       ///< sufficient-decrease constant of the backtracking line search
  HessianMode hessian = HessianMode::exact;  ///< or per-element PSD projection of the elastic Hessian
  /// Where a step's incremental potential is not convex (a thin sheet snapping between two shapes) it can
  /// have several minima, and Newton from the extrapolation may pass a saddle and leave it on whichever
  /// side round-off picks: a rollout then jumps between minima under 1e-8 rad changes of the controls
  /// (measured on the 1 cm two-arm toss, tests/scene/data/cloth_toss_2arm_thin.json). So when a Hessian on
  /// the way is not positive definite, the step is first taken as two half steps (themselves so, up to
  /// this depth), where inertia M/(h/2)² outweighs the negative stiffness, and the full step solved from
  /// where they end: the minimum the finer dynamics reaches. The result is still the full step's own
  /// solution (its derivatives unchanged). 0: off.
  int branch_selection_depth = 2;
  LinearSolverKind linear_solver = LinearSolverKind::automatic;
  /// Chord (modified) Newton: after a full, unshifted Newton step, the next iterations reuse that
  /// factorization instead of refactoring, for as long as each of them is a full step that satisfies the
  /// Armijo condition and shrinks ‖g‖ by at least this factor; a chord step that fails those tests is
  /// replaced by a fresh Newton iteration. The convergence test (tolerance, step_tolerance) is unchanged, and
  /// the factorization at the solution (for the derivatives) is always a fresh one of the exact ∂g/∂x_{i+1}.
  /// A chord iteration costs one solve, one energy and one gradient, a fresh one an assembly and a
  /// factorization more; the default was measured faster than plain Newton on the benchmark bar from 68 to
  /// 5100 nodes (docs/benchmarks.md, "Rollout floor").
  /// 0: off, a fresh factorization at every iteration (plain Newton).
  double chord_contraction = 0.1;

  /// Throws InputError naming the offending field.
  void validate(const std::string& where = "newton") const;
};

enum class StepStatus {
  converged,
  max_iterations,
  line_search_failed,
  invalid_start,
  /// Converged, but the exact Hessian at the solution is not positive definite (a saddle or degenerate
  /// minimum of the incremental potential: an unstable equilibrium, e.g. a sheet at its buckling point), so
  /// the step's implicit-function-theorem derivatives do not exist. Only when the factorization at the
  /// solution was asked for (an optimizer's rollout); a plain simulation reports such a step converged.
  unstable_solution,
};
std::string_view to_string(StepStatus status);

}  // namespace fling
