// SPDX-License-Identifier: MIT
#pragma once
/// Solving a scene, the one entry point of `fling solve` and Python's fling.solve(): the scene's problem, the
/// initial guess, the chosen solver with its options, and the checks of the plan (task metrics, joint limits,
/// replay, refined rollout). Progress goes to a per-iteration callback; core/interrupt.hpp's stop request
/// ends the solve after the current iteration with the best iterate.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fling/api/plan_checks.hpp"
#include "fling/api/robust_solve.hpp"
#include "fling/api/solve_settings.hpp"
#include "fling/opt/solve_result.hpp"
#include "fling/opt/spline/spline_export.hpp"
#include "fling/scene/accuracy_solve.hpp"
#include "fling/scene/scene.hpp"
#include "fling/scene/scene_problem.hpp"

namespace fling {

/// What Ipopt (direct collocation) reports beyond a SolveResult: its own (X, U) against the single-shooting
/// rollout of its controls, equal at convergence.
struct IpoptReport {
  std::string status;  ///< Ipopt's SolverReturn, e.g. "SUCCESS"
  double collocation_objective = 0;
  double final_violation = 0;          ///< max |g| at Ipopt's final (X, U), N
  double rollout_state_distance = 0;   ///< m
  std::string rollout;                 ///< "ok" or the rollout's failure
  std::string constraint_scaling;      ///< "force_scale" or "gradient-based"
  double proximal_initial = 0;
  std::string hessian;                 ///< "exact" or "gauss_newton"
  std::vector<std::pair<std::string, std::string>> options;  ///< as given (scene, then settings)
};

/// An accuracy-controlled solve's levels (SolveSettings::accuracy).
struct AccuracyReport {
  AccuracyOptions options;
  std::vector<AccuracyLevel> levels;
  bool reached = false;
  std::vector<TaskMetric> extrapolated;  ///< continuous-time estimates from the last level's h and h/2
};

/// A spline plan at a robot controller's rate, exact from the spline, against the URDF's limits.
struct ExportReport {
  double rate = 0;  ///< Hz
  SampledJointTrajectory samples;
  std::vector<SplineJointReport> joints;
  bool within_limits() const;
};

struct ScenePlan {
  /// The scene the plan was solved on: the given one, with --knot-spacing's spline, at the accuracy loop's
  /// final h.
  std::shared_ptr<const Scene> scene;
  std::shared_ptr<const ControlSpline> spline;  ///< spline controls: result.knots are its free knots
  std::vector<std::string> spline_term_names;   ///< after term_names in result.term_values
  std::optional<AccuracyReport> accuracy;
  std::optional<ExportReport> exported;
  SolverKind solver = SolverKind::newton;
  std::string initial_guess;  ///< "hold", "scene" (its controls), "given", or the CSV's path
  int max_iterations = 0;     ///< the cap the solver ran with
  SolveResult result;
  std::vector<std::string> term_names;  ///< parallel to result.term_values (several terms may share a name)
  double cpu_seconds = 0;     ///< process CPU time of the solve (all threads)
  std::vector<TaskMetric> task;
  JointLimitReport joint_limits;
  std::optional<ReplayCheck> replay;    ///< Newton, iLQR, DDP (Ipopt's trajectory already is the replay)
  std::optional<RefinedCheck> refined;  ///< when settings.refine > 1
  std::optional<IpoptReport> ipopt;
  std::optional<RobustReport> robust;  ///< a scene with a "robust" section: every variant's task (robust_solve.hpp)
};

using IterationCallback = std::function<void(const IterationLog&)>;
using AccuracyLevelCallback = std::function<void(const AccuracyLevel&)>;

/// Solves the scene's objective. InputError for bad settings or a scene without robot or objective, before
/// any simulation. The plan keeps the scene it was solved on (plan.scene).
ScenePlan solve_scene(const Scene& scene, const SolveSettings& settings, const IterationCallback& on_iteration = {},
                      const AccuracyLevelCallback& on_level = {});

/// solve_scene for a scene with a "robust" section (robust_solve.cpp): Newton only; InputError for another
/// solver, spline controls or the accuracy loop.
ScenePlan solve_robust_scene(const Scene& scene, const SolveSettings& settings, const IterationCallback& on_iteration = {});

}  // namespace fling
