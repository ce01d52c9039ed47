// SPDX-License-Identifier: MIT
#include "fling/api/robust_solve.hpp"

#include <ctime>

#include "fling/api/checkpoint.hpp"
#include "fling/api/solve_scene.hpp"
#include "fling/core/error.hpp"
#include "fling/opt/robust/robust_newton.hpp"
#include "fling/scene/robust_scene.hpp"

namespace fling {

ScenePlan solve_robust_scene(const Scene& scene, const SolveSettings& settings, const IterationCallback& on_iteration) {
  const std::string& file = scene.spec.file;
  FLING_CHECK(settings.solver == SolverKind::newton, file, "--solver", std::string(to_string(settings.solver)),
              "a robust scene is solved by Newton only (iLQR/DDP and Ipopt work on one model's dynamics)");
  FLING_CHECK(!settings.knot_spacing, file, "--knot-spacing", "", "spline controls are not supported with \"robust\"");
  FLING_CHECK(!settings.accuracy && !scene.spec.solver.accuracy, file, "--accuracy", "",
              "the accuracy loop is not supported with \"robust\"");
  ScenePlan plan;
  plan.scene = std::make_shared<const Scene>(scene);
  plan.solver = SolverKind::newton;
  const RobustScene robust = build_robust_scene(scene);
  const NewtonSolverOptions newton = newton_options(scene, settings);
  plan.max_iterations = newton.max_iterations;
  bool held = false;
  MatX U0;
  if (settings.initial_controls) U0 = *settings.initial_controls, plan.initial_guess = settings.resume ? "checkpoint" : "given";
  else U0 = scene_controls(scene, settings.initial_csv, held), plan.initial_guess = held ? "hold" : "scene";
  FLING_CHECK(!settings.resume || settings.initial_controls, file, "--resume", "", "the checkpoint has no iterate");
  FLING_CHECK(!settings.resume_levels, file, "--resume", "", "the checkpoint is of an accuracy-controlled solve");
  SolveHooks hooks;
  if (settings.resume) hooks.resume = &*settings.resume;
  if (!settings.checkpoint.empty())
    hooks.on_iterate = [&](const SolveResult& best, const SolverState& state) {
      write_solve_checkpoint(file, settings, best.controls, SolveResume{state, best.log});
    };
  const std::clock_t cpu = std::clock();
  plan.result = solve_robust_newton(robust.problem, U0, newton, on_iteration, hooks);
  plan.cpu_seconds = static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC;
  plan.term_names = robust.problem.variant_names;
  plan.term_names.push_back("joint_terms");

  // The plan's own output is the nominal model's motion; every variant's task beside it.
  const Problem nominal = build_problem(scene, scene_objective(scene));
  plan.result.trajectory = simulate(nominal, plan.result.controls, false);
  const SolveResult& r = plan.result;
  plan.task = task_metrics(scene, r.trajectory.states);
  plan.joint_limits = joint_limit_report(scene, r.controls);
  if (r.trajectory.ok()) plan.replay = replay_check(nominal, r);
  if (settings.refine > 1 && r.trajectory.ok())
    plan.refined = refined_check(scene, r.controls, r.trajectory.states, settings.refine);
  RobustReport report;
  report.aggregate = robust.problem.aggregate == RobustAggregate::mean ? "mean" : "smooth_max";
  report.sharpness = robust.problem.sharpness;
  const RobustEvaluation e = robust_evaluate(robust.problem, r.controls, false);
  for (size_t v = 0; v < robust.scenes.size(); ++v) {
    RobustVariantReport vr;
    vr.name = robust.problem.variant_names[v];
    vr.ok = e.trajectories[v].ok();
    vr.task_value = e.task_values[static_cast<Eigen::Index>(v)];
    if (vr.ok) vr.task = task_metrics(*robust.scenes[v], e.trajectories[v].states);
    report.variants.push_back(vr);
  }
  plan.robust = std::move(report);
  return plan;
}

}  // namespace fling
