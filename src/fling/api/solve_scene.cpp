// SPDX-License-Identifier: MIT
#include "fling/api/solve_scene.hpp"

#include <ctime>

#include "fling/core/error.hpp"
#include "fling/opt/ddp_solver.hpp"
#include "fling/opt/newton_solver.hpp"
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

MatX initial_guess(const Scene& scene, const SolveSettings& settings, std::string& description) {
  if (settings.initial_controls) {
    description = "given";
    return *settings.initial_controls;
  }
  bool held = false;
  MatX U0 = scene_controls(scene, settings.initial_csv, held);
  description = held ? "hold" : settings.initial_csv.empty() ? "scene" : settings.initial_csv;
  return U0;
}

}  // namespace

ScenePlan solve_scene(const Scene& scene, const SolveSettings& settings, const IterationCallback& on_iteration) {
  const Objective objective = scene_objective(scene);
  const Problem problem = build_problem(scene, objective);
  ScenePlan plan;
  plan.solver = settings.solver;
  plan.term_names = problem.term_names;
  FLING_CHECK(settings.solver != SolverKind::ipopt || has_ipopt(), scene.spec.file, "--solver", "ipopt",
              "this fling was built without Ipopt (FLING_WITH_IPOPT=OFF)");
#ifdef FLING_WITH_IPOPT
  const IpoptSolverOptions ipopt =
      settings.solver == SolverKind::ipopt ? ipopt_options(scene, settings) : IpoptSolverOptions{};
#endif
  const NewtonSolverOptions newton =
      settings.solver == SolverKind::ipopt ? NewtonSolverOptions{} : newton_options(scene, settings);
  const IlqrOptions ilqr = ilqr_options(scene, settings);
  plan.max_iterations = settings.solver == SolverKind::newton ? newton.max_iterations : ilqr.max_iterations;
  const MatX U0 = initial_guess(scene, settings, plan.initial_guess);

  const std::clock_t cpu_start = std::clock();
  switch (settings.solver) {
    case SolverKind::newton: plan.result = solve_newton(problem, U0, newton, on_iteration); break;
    case SolverKind::ilqr:
    case SolverKind::ddp: plan.result = solve_ilqr(problem, U0, ilqr, on_iteration); break;
    case SolverKind::ipopt:
#ifdef FLING_WITH_IPOPT
      plan.result = run_ipopt(problem, U0, ipopt, on_iteration, plan);
#endif
      break;
  }
  plan.cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;

  const SolveResult& r = plan.result;
  plan.task = task_metrics(scene, r.trajectory.states);
  plan.joint_limits = joint_limit_report(scene, r.controls);
  if (settings.solver != SolverKind::ipopt && r.trajectory.ok()) plan.replay = replay_check(problem, r);
  if (settings.refine > 1 && r.trajectory.ok())
    plan.refined = refined_check(scene, r.controls, r.trajectory.states, settings.refine);
  return plan;
}

}  // namespace fling
