// SPDX-License-Identifier: MIT
#include "fling/api/solve_scene.hpp"

#include <ctime>

#include "fling/api/checkpoint.hpp"
#include "fling/core/error.hpp"
#include "fling/opt/ddp_solver.hpp"
#include "fling/opt/newton_solver.hpp"
#include "fling/opt/spline/knot_objective.hpp"
#include "fling/opt/spline/spline_samples.hpp"
#ifdef FLING_WITH_IPOPT
#include "fling/opt/collocation/ipopt_solver.hpp"
#endif

namespace fling {

bool has_ipopt() {
#ifdef FLING_WITH_IPOPT
  return true;
#else
  return false;
#endif
}

namespace {

#ifdef FLING_WITH_IPOPT
/// The scene's "solver/ipopt" options, then the settings' (later ones win in Ipopt).
IpoptSolverOptions ipopt_options(const Scene& scene, const SolveSettings& settings) {
  IpoptSolverOptions o;
  o.scale_by_force = !settings.ipopt_gradient_scaling;
  o.proximal.initial = settings.ipopt_proximal.value_or(scene.spec.solver.ipopt_proximal);
  // Newton's switching variants have no collocation counterpart; adaptive (Newton's default) means Gauss–Newton.
  const std::string hessian = settings.hessian.value_or(scene.spec.solver.ipopt_exact_hessian ? "full" : "gauss_newton");
  FLING_CHECK(hessian == "gauss_newton" || hessian == "full" || hessian == "adaptive", scene.spec.file, "--hessian",
              hessian, "Ipopt takes gauss_newton (the paper's) or full (the exact Hessian of the Lagrangian)");
  o.hessian = hessian == "full" ? CollocationHessian::exact : CollocationHessian::gauss_newton;
  for (const SolverOptionSpec& s : scene.spec.solver.ipopt) o.options.push_back({s.name, s.value, scene.spec.file, s.field});
  // The settings' iteration cap wins over the scene's "ipopt": {"max_iter": ...} (options set later win).
  if (settings.max_iterations) o.options.push_back({"max_iter", std::to_string(*settings.max_iterations), "", "--max-iterations"});
  for (const std::string& text : settings.ipopt_options) {
    const size_t eq = text.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("", "--ipopt-option", text, "expected name=value, e.g. --ipopt-option tol=1e-9");
    o.options.push_back({text.substr(0, eq), text.substr(eq + 1), "", "--ipopt-option"});
  }
  validate_ipopt_options(o.options);  // fail before any simulation
  return o;
}

SolveResult run_ipopt(const Problem& problem, const MatX& U0, const IpoptSolverOptions& options,
                      const IterationCallback& on_iteration, ScenePlan& plan) {
  IpoptResult ir = solve_ipopt(problem, U0, options, on_iteration);
  IpoptReport report;
  report.status = ir.ipopt_status;
  report.collocation_objective = ir.collocation_objective;
  report.final_violation = ir.final_violation;
  report.rollout_state_distance = ir.rollout_state_distance;
  report.rollout = ir.solve.trajectory.ok() ? "ok" : ir.solve.trajectory.failure_message(problem.time_step());
  report.constraint_scaling = options.scale_by_force ? "force_scale" : "gradient-based";
  report.proximal_initial = options.proximal.initial;
  report.hessian = options.hessian == CollocationHessian::exact ? "exact" : "gauss_newton";
  for (const IpoptOption& o : options.options) report.options.emplace_back(o.name, o.value);
  plan.ipopt = std::move(report);
  return std::move(ir.solve);
}
#endif

MatX initial_guess(const Scene& scene, const SolveSettings& settings, std::string& description, bool& held) {
  held = false;
  if (settings.initial_controls) {
    description = "given";
    return *settings.initial_controls;
  }
  MatX U0 = scene_controls(scene, settings.initial_csv, held);
  description = held ? "hold" : settings.initial_csv.empty() ? "scene" : settings.initial_csv;
  return U0;
}

std::shared_ptr<const Scene> scene_with_spline(const Scene& scene, const SolveSettings& settings) {
  if (!settings.knot_spacing) return std::make_shared<const Scene>(scene);
  SceneSpec spec = scene.spec;
  spec.solver.spline = SplineSpec{*settings.knot_spacing, "--knot-spacing"};
  return std::make_shared<const Scene>(build_scene(spec));
}

std::optional<AccuracyOptions> accuracy_options(const Scene& scene, const SolveSettings& settings) {
  if (!settings.accuracy && !scene.spec.solver.accuracy) return std::nullopt;
  AccuracyOptions o;
  o.tolerance = settings.accuracy.value_or(scene.spec.solver.accuracy.value_or(0));
  if (settings.accuracy_levels) o.max_levels = *settings.accuracy_levels;
  else if (scene.spec.solver.accuracy_levels) o.max_levels = *scene.spec.solver.accuracy_levels;
  FLING_CHECK(o.max_levels >= 1, scene.spec.file, settings.accuracy_levels ? "--accuracy-levels" : "/solver/accuracy_levels",
              std::to_string(o.max_levels), "the accuracy loop needs at least 1 level");
  o.validate(scene.spec.file, settings.accuracy ? "--accuracy" : "/solver/accuracy");
  FLING_CHECK(settings.solver != SolverKind::ipopt, scene.spec.file, "--accuracy", std::to_string(o.tolerance),
              "accuracy-controlled solves run Newton, iLQR or DDP");
  return o;
}

std::optional<double> export_rate(const Scene& scene, const Problem& problem, const SolveSettings& settings) {
  const std::optional<double> rate = settings.export_rate ? settings.export_rate : scene.spec.solver.export_rate;
  if (rate) {
    const std::string field = settings.export_rate ? "--export-rate" : "/solver/export_rate";
    FLING_CHECK(*rate > 0, scene.spec.file, field, std::to_string(*rate), "the export rate must be > 0 (Hz)");
    FLING_CHECK(problem.spline != nullptr, scene.spec.file, field, std::to_string(*rate),
                "a robot-rate export needs spline controls (solver/controls/spline or --knot-spacing)");
  }
  return rate;
}

}  // namespace

bool ExportReport::within_limits() const {
  for (const SplineJointReport& j : joints)
    if (!j.within_position_limits || !j.within_velocity_limit) return false;
  return true;
}

ScenePlan solve_scene(const Scene& given, const SolveSettings& settings, const IterationCallback& on_iteration,
                      const AccuracyLevelCallback& on_level) {
  if (given.spec.robust) return solve_robust_scene(given, settings, on_iteration);
  ScenePlan plan;
  plan.scene = scene_with_spline(given, settings);
  Problem problem = build_problem(*plan.scene, scene_objective(*plan.scene));
  plan.solver = settings.solver;
  FLING_CHECK(settings.solver != SolverKind::ipopt || has_ipopt(), given.spec.file, "--solver", "ipopt",
              "this fling was built without Ipopt (FLING_WITH_IPOPT=OFF)");
#ifdef FLING_WITH_IPOPT
  const IpoptSolverOptions ipopt =
      settings.solver == SolverKind::ipopt ? ipopt_options(*plan.scene, settings) : IpoptSolverOptions{};
#endif
  const NewtonSolverOptions newton =
      settings.solver == SolverKind::ipopt ? NewtonSolverOptions{} : newton_options(*plan.scene, settings);
  const IlqrOptions ilqr = ilqr_options(*plan.scene, settings);
  try {  // what the model's damping rules out, before any work, naming the scene
    const StepModel& model = *plan.scene->model;
    if (settings.solver == SolverKind::ipopt) model.require_constant_lag_blocks("direct collocation (Ipopt)");
  } catch (const InputError& e) {
    throw e.located(given.spec.file);
  }
  plan.max_iterations = settings.solver == SolverKind::newton ? newton.max_iterations : ilqr.max_iterations;
  const std::optional<AccuracyOptions> accuracy = accuracy_options(*plan.scene, settings);
  const std::optional<double> rate = export_rate(*plan.scene, problem, settings);
  bool held = false;
  MatX U0 = initial_guess(*plan.scene, settings, plan.initial_guess, held);
  if (settings.resume || settings.resume_levels) {
    FLING_CHECK(settings.solver != SolverKind::ipopt, given.spec.file, "--resume", "",
                "only Newton, iLQR and DDP solves continue from a checkpoint");
    FLING_CHECK(!settings.resume_levels || accuracy, given.spec.file, "--resume", "",
                "the checkpoint is of an accuracy-controlled solve: give its --accuracy");
    FLING_CHECK(settings.resume_levels || !accuracy, given.spec.file, "--resume", "",
                "the checkpoint is of a single solve, not of an accuracy-controlled one");
    FLING_CHECK(settings.initial_controls.has_value(), given.spec.file, "--resume", "", "the checkpoint has no iterate");
    plan.initial_guess = "checkpoint";
  } else if (problem.spline) {  // the knots closest to the initial guess (exact when holding)
    U0 = held ? problem.spline->held_knots() : fit_knots(problem_step_samples(problem), *problem.spline, U0);
  }
  // The accuracy loop's levels done (checkpointed with every iterate of the level after them) and the level
  // the solver's resume state belongs to: only the first level this call runs.
  std::vector<AccuracyLevel> levels_done = settings.resume_levels.value_or(std::vector<AccuracyLevel>{});
  const int resumed_level = static_cast<int>(levels_done.size());
  const bool checkpointed = !settings.checkpoint.empty() && settings.solver != SolverKind::ipopt;
  const auto write_state = [&](const MatX& decision, std::optional<SolveResume> state) {
    write_solve_checkpoint(given.spec.file, settings, decision, std::move(state), accuracy ? &levels_done : nullptr);
  };
  const auto hooks_at = [&](int level) {
    SolveHooks hooks;
    if (settings.resume && level == resumed_level) hooks.resume = &*settings.resume;
    if (checkpointed)
      hooks.on_iterate = [&write_state, spline = problem.spline != nullptr](const SolveResult& best, const SolverState& state) {
        write_state(spline ? best.knots : best.controls, SolveResume{state, best.log});
      };
    return hooks;
  };

  const auto solve_once = [&](const Problem& p, const MatX& initial, int level) {
    const SolveHooks hooks = hooks_at(level);
    switch (settings.solver) {
      case SolverKind::newton: return solve_newton(p, initial, newton, on_iteration, hooks);
      case SolverKind::ilqr:
      case SolverKind::ddp: return solve_ilqr(p, initial, ilqr, on_iteration, hooks);
      case SolverKind::ipopt:
#ifdef FLING_WITH_IPOPT
        return run_ipopt(p, initial, ipopt, on_iteration, plan);
#endif
        break;
    }
    return SolveResult{};
  };
  const std::clock_t cpu_start = std::clock();
  if (accuracy) {
    // Halve h until the plan's task metrics at h and h/2 agree; each level from the previous one's knots.
    AccuracyResult a = solve_to_accuracy(
        *plan.scene, U0, *accuracy,
        [&](const Scene&, const Problem& p, const MatX& initial, int level) { return solve_once(p, initial, level); },
        on_level,
        [&](const std::vector<AccuracyLevel>& done, const MatX& next_initial) {
          levels_done = done;
          if (checkpointed) write_state(next_initial, std::nullopt);
        },
        settings.resume_levels ? &*settings.resume_levels : nullptr);
    plan.accuracy = AccuracyReport{*accuracy, std::move(a.levels), a.reached, std::move(a.extrapolated)};
    plan.scene = std::make_shared<const Scene>(std::move(a.scene));
    problem = build_problem(*plan.scene, scene_objective(*plan.scene));
    plan.result = std::move(a.solve);
  } else {
    plan.result = solve_once(problem, U0, 0);
  }
  plan.cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  plan.term_names = problem.term_names;
  plan.spline = problem.spline;
  plan.spline_term_names = problem.spline_term_names;

  const Scene& scene = *plan.scene;
  const SolveResult& r = plan.result;
  plan.task = task_metrics(scene, r.trajectory.states);
  plan.joint_limits = joint_limit_report(scene, r.controls);
  if (settings.solver != SolverKind::ipopt && r.trajectory.ok()) plan.replay = replay_check(problem, r);
  if (settings.refine > 1 && r.trajectory.ok())
    plan.refined = refined_check(scene, r.controls, r.trajectory.states, settings.refine, problem.spline.get(), &r.knots);
  if (problem.spline) {
    ExportReport e;
    e.rate = rate.value_or(default_export_rate(*problem.spline));
    e.samples = sample_joint_trajectory(*problem.spline, r.knots, e.rate);
    e.joints = spline_joint_report(e.samples, controlled_limits(*scene.robot), controlled_names(*scene.robot));
    plan.exported = std::move(e);
  }
  return plan;
}

}  // namespace fling
