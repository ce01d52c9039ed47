// SPDX-License-Identifier: MIT
#pragma once
/// How to solve a scene — what `fling solve` and Python's fling.solve() take — and the mapping of those
/// settings, with the scene's own "solver" section, onto each solver's options. Names are checked here,
/// once, for every front end.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fling/core/types.hpp"
#include "fling/opt/ddp_solver.hpp"
#include "fling/opt/newton_solver.hpp"
#include "fling/opt/solve_result.hpp"
#include "fling/scene/accuracy_solve.hpp"
#include "fling/scene/scene.hpp"

namespace fling {

enum class SolverKind { newton, ilqr, ddp, ipopt };

std::string_view to_string(SolverKind solver);
/// "newton", "ilqr", "ddp" or "ipopt". Throws InputError(file, field, name) otherwise.
SolverKind parse_solver(const std::string& name, const std::string& file = "", const std::string& field = "solver");
/// True when this build has the Ipopt solver (CMake FLING_WITH_IPOPT).
bool has_ipopt();

struct SolveSettings {
  SolverKind solver = SolverKind::newton;
  /// Newton: gauss_newton, full, hybrid or adaptive (the default). Ipopt: gauss_newton (also for adaptive)
  /// or full (default: the scene's solver/ipopt_hessian). iLQR/DDP: unused.
  std::optional<std::string> hessian;
  /// Iteration cap; wins over the scene's solver/max_iterations (and Ipopt's max_iter).
  std::optional<int> max_iterations;
  std::vector<std::string> ipopt_options;  ///< "name=value", after the scene's solver/ipopt
  bool ipopt_gradient_scaling = false;     ///< Ipopt's gradient-based scaling instead of the force scale
  std::optional<double> ipopt_proximal;    ///< else the scene's solver/ipopt_proximal
  /// The initial guess (#steps × n_c); else `initial_csv`; else the scene's controls, or hold.
  std::optional<MatX> initial_controls;
  std::string initial_csv;
  /// The scene was loaded with this parameter file over its material (load_scene(path, material): `fling solve
  /// --material identified.json`); a checkpoint keeps it, so a resumed solve loads the same scene. Empty: none.
  std::string material;
  /// Also roll the plan out at h/refine (the refined check); ≤ 1: not.
  int refine = 2;
  /// Spline controls with knots every this many seconds (wins over the scene's solver/controls/spline).
  std::optional<double> knot_spacing;
  /// Accuracy-controlled solve (scene/accuracy_solve.hpp): halve h until the plan's task metrics at h and h/2
  /// agree within this (m; velocities 10× in m/s). Else the scene's solver/accuracy; unset: one solve.
  std::optional<double> accuracy;
  /// The accuracy loop's most levels (≥ 1). Else the scene's solver/accuracy_levels, else 6.
  std::optional<int> accuracy_levels;
  /// Spline controls: controls.csv and joint_trajectory.json sampled exactly at this rate (Hz). Else the
  /// scene's solver/export_rate, else 10 samples per knot interval.
  std::optional<double> export_rate;
  /// Newton, iLQR, DDP, also in the accuracy loop: after every iteration (and at the start of each further
  /// level), the best iterate, the solver's state and the levels done are written here (api/checkpoint.hpp),
  /// atomically. Empty: none.
  std::string checkpoint;
  /// Continue a checkpointed solve: its state and log; initial_controls is then its iterate (U, or a
  /// spline's free knots, as they are). Unset with resume_levels: the level starts from initial_controls.
  std::optional<SolveResume> resume;
  /// Continue an accuracy-controlled solve after these levels (a checkpoint's), at the next one.
  std::optional<std::vector<AccuracyLevel>> resume_levels;
};

/// The iteration cap a solve of `scene` runs with: settings.max_iterations, else the scene's
/// solver/max_iterations, else the solvers' default (100).
int iteration_cap(const Scene& scene, const SolveSettings& settings);
/// Newton's options for `scene` under `settings` (InputError for a bad hessian name).
NewtonSolverOptions newton_options(const Scene& scene, const SolveSettings& settings);
/// iLQR's (DDP's with settings.solver == ddp) options.
IlqrOptions ilqr_options(const Scene& scene, const SolveSettings& settings);

}  // namespace fling
