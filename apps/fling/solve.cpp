// SPDX-License-Identifier: MIT
// `fling solve`: the command-line shell over fling::solve_scene and write_solve_folder (src/fling/api/).
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "fling/api/checkpoint.hpp"
#include "fling/api/result_folder.hpp"
#include "fling/api/solve_scene.hpp"
#include "fling/core/error.hpp"
#include "fling/core/interrupt.hpp"

namespace fling::cli {
namespace {

struct SolveArgs {
  std::string scene;
  std::string out = "out/solve";
  bool out_given = false;
  std::string solver = "newton";
  std::string initial;
  int max_iterations = -1;
  std::optional<std::string> hessian;  ///< else Newton's adaptive, or the scene's solver/ipopt_hessian
  std::vector<std::string> ipopt_options;  ///< "name=value", after the scene's
  bool ipopt_gradient_scaling = false;
  std::optional<double> ipopt_proximal;  ///< else the scene's solver/ipopt_proximal
  int refine = 2;  ///< also roll the plan out at h/refine (≤ 1: not)
  std::optional<double> accuracy;      ///< else the scene's solver/accuracy; unset: one solve at the scene's h
  std::optional<int> accuracy_levels;  ///< else the scene's solver/accuracy_levels, else 6
  std::optional<double> export_rate;   ///< Hz, else the scene's solver/export_rate, else 10 per knot interval
  std::optional<double> knot_spacing;  ///< s: spline controls with this spacing (wins over the scene's)
  std::string resume;  ///< a result folder holding a checkpoint.json
  std::string material;  ///< a parameter file over the scene's material
  int every = 1;  ///< ParaView series: every N-th frame (and the last)
  bool quiet = false;
};

SolveSettings settings_of(const SolveArgs& args) {
  SolveSettings s;
  s.solver = parse_solver(args.solver, args.scene, "--solver");
  s.hessian = args.hessian;
  if (args.max_iterations >= 0) s.max_iterations = args.max_iterations;
  s.ipopt_options = args.ipopt_options;
  s.ipopt_gradient_scaling = args.ipopt_gradient_scaling;
  s.ipopt_proximal = args.ipopt_proximal;
  s.initial_csv = args.initial;
  s.refine = args.refine;
  s.accuracy = args.accuracy;
  s.accuracy_levels = args.accuracy_levels;
  s.export_rate = args.export_rate;
  s.knot_spacing = args.knot_spacing;
  s.material = args.material;
  return s;
}

/// One line of a refined check for the console.
void print_refined(const RefinedCheck& c) {
  std::printf("  at h/%d (the same joint trajectory): ", c.factor);
  if (!c.ok) {
    std::printf("the rollout fails at step %d\n", c.failed_step);
    return;
  }
  std::printf("states differ by up to %.3e m", c.max_state_difference);
  for (const TaskMetric& m : c.task) {
    if (m.kind == "target") std::printf("; %s %.2f mm", m.name.c_str(), 1e3 * m.distance);
    if (m.kind == "placement")
      std::printf("; %s mean %.2f / max %.2f mm", m.name.c_str(), 1e3 * m.distance, 1e3 * m.max_distance);
  }
  std::printf("\n");
}

void print_replay_warning(const ReplayCheck& c) {
  if (!c.ok)
    std::fprintf(stderr, "  warning: a fresh rollout of these controls fails at step %d: the trajectory passes a step "
                 "with several nearby solutions (likely a fold)\n", c.failed_step);
  else if (!c.reproduced)
    std::fprintf(stderr, "  warning: a fresh rollout of these controls differs by %.3e m (objective %.6e): the "
                 "trajectory passes a step with several nearby solutions (likely a fold)\n", c.max_state_difference,
                 c.objective);
}

/// The robot-rate export and the accuracy loop's outcome, for the console.
void print_export(const ExportReport& e) {
  const auto fastest = std::max_element(e.joints.begin(), e.joints.end(), [](const auto& a, const auto& b) {
    return a.peak_velocity / a.velocity_limit < b.peak_velocity / b.velocity_limit;
  });
  if (fastest == e.joints.end()) return;
  std::printf("  exported %zu samples at %.4g Hz (exact spline rates): fastest %s at %.0f%% of its velocity limit, %s the "
              "URDF limits\n", e.samples.times.size(), e.rate, fastest->joint.c_str(),
              100 * fastest->peak_velocity / fastest->velocity_limit, e.within_limits() ? "within" : "BEYOND");
}

void print_accuracy(const AccuracyReport& a, double final_time_step) {
  std::printf("  accuracy %.3g m: %s at h = %.6g s after %zu levels; extrapolated to continuous time:",
              a.options.tolerance, a.reached ? "reached" : "NOT reached", final_time_step, a.levels.size());
  for (const TaskMetric& m : a.extrapolated) {
    if (m.kind == "target") std::printf(" %s %.3f mm;", m.name.c_str(), 1e3 * m.distance);
    if (m.kind == "velocity") std::printf(" %s %.4f m/s;", m.name.c_str(), m.speed);
    if (m.kind == "placement") std::printf(" %s mean %.3f mm;", m.name.c_str(), 1e3 * m.distance);
  }
  std::printf("\n");
}

/// `--resume DIR`: the checkpoint's scene, settings, iterate and state; the command line may raise the
/// iteration cap and choose another output folder (default: DIR itself).
void resume_from(SolveArgs& args, SolveSettings& settings) {
  SolveCheckpoint c = read_checkpoint(args.resume + "/checkpoint.json");
  FLING_CHECK(args.scene.empty() || args.scene == c.scene_file, args.resume + "/checkpoint.json", "scene_file",
              c.scene_file, "the checkpoint is of another scene than ", args.scene);
  args.scene = c.scene_file;
  if (!args.out_given) args.out = args.resume;
  FLING_CHECK(args.material.empty() || args.material == c.settings.material, args.resume + "/checkpoint.json",
              "settings/material", c.settings.material, "the checkpoint's solve had another --material than ", args.material);
  const std::optional<int> cap = settings.max_iterations;
  settings = c.settings;
  if (cap) settings.max_iterations = cap;
  settings.initial_controls = std::move(c.decision);
  settings.resume = std::move(c.resume);
  settings.resume_levels = std::move(c.accuracy_levels);
  if (args.quiet) return;
  std::string where;
  if (settings.resume_levels) where = "accuracy level " + std::to_string(settings.resume_levels->size()) + ", ";
  if (settings.resume) {
    char at[96];
    std::snprintf(at, sizeof at, "iteration %d (O = %.6e)", settings.resume->state.iteration,
                  settings.resume->log.back().objective);
    where += at;
  } else {
    where += "its start";
  }
  std::fprintf(stderr, "fling solve: resuming %s at %s from %s/checkpoint.json\n", args.scene.c_str(), where.c_str(),
               args.resume.c_str());
}

void run_solve(SolveArgs args) {
  SolveSettings settings = settings_of(args);
  if (!args.resume.empty()) resume_from(args, settings);
  FLING_CHECK(!args.scene.empty(), "", "scene", "", "give a scene file (or --resume DIR)");
  const Scene scene = load_scene(args.scene, settings.material);
  const int cap = iteration_cap(scene, settings);
  if (!args.quiet) {
    const int joints = scene.has_robot() ? scene.robot->num_controlled() : 0;
    const std::optional<double> spacing =
        args.knot_spacing ? args.knot_spacing
                          : (scene.spec.solver.spline ? std::optional<double>(scene.spec.solver.spline->knot_spacing)
                                                      : std::nullopt);
    char variables[160];
    if (spacing)
      std::snprintf(variables, sizeof variables, "knots every %g s × %d joints, %d steps of %g s", *spacing, joints,
                    scene.spec.steps, scene.spec.time_step);
    else
      std::snprintf(variables, sizeof variables, "%d steps × %d joints = %d variables", scene.spec.steps, joints,
                    scene.spec.steps * joints);
    std::fprintf(stderr, "fling solve: %s — %s, %s, %d nodes; initial guess: %s\n", scene.spec.name.c_str(),
                 args.solver.c_str(), variables, scene.mesh.num_nodes(),
                 args.initial.empty() ? (scene.spec.controls_csv.empty() ? "hold the initial configuration"
                                                                         : "the scene's controls")
                                      : args.initial.c_str());
  }
  const bool collocation = settings.solver == SolverKind::ipopt;
  const auto progress = [&](const IterationLog& l) {
    if (args.quiet) return;
    if (collocation) {  // the iterates violate the dynamics until convergence
      std::fprintf(stderr, "  iter %3d  O = %.6e  max|g| = %.3e N  |g| = %.3e N  inf_du = %.3e  alpha = %.3g  lambda = %.1e  %.2f s\n",
                   l.iteration, l.objective, l.constraint_violation, l.constraint_violation_norm, l.dual_infeasibility,
                   l.alpha, l.lambda, l.seconds);
      return;
    }
    const double per = l.iteration > 0 ? l.seconds / l.iteration : 0.0;
    std::fprintf(stderr, "  iter %3d  O = %.6e  |dO/dU| = %.3e  lambda = %.1e  alpha = %.3g%s  rollouts %2d  %.2f s",
                 l.iteration, l.objective, l.gradient_norm, l.lambda, l.alpha, l.exact_hessian ? " (exact H)" : "",
                 l.rollouts, l.seconds);
    if (l.iteration > 0) std::fprintf(stderr, "  (%.2f s/iter, at most %.0f s more)", per, per * (cap - l.iteration));
    std::fprintf(stderr, "\n");
  };
  // Ctrl-C (or SIGTERM) ends the solve after the current iteration and still writes every result; a second
  // one kills as usual.
  const auto on_signal = [](int sig) {
    request_stop();
    std::signal(sig, SIG_DFL);
  };
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (!args.quiet) std::fprintf(stderr, "  (Ctrl-C stops after the current iteration and writes the best iterate)\n");
  const auto on_level = [&](const AccuracyLevel& l) {
    if (args.quiet) return;
    std::fprintf(stderr, "  level h = %.6g s (%d steps): %s after %d iterations, %.1f CPU s; change at h/2 %.3f mm (%s), "
                 "%.4f m/s (%s): %s\n", l.time_step, l.steps, std::string(to_string(l.status)).c_str(), l.iterations,
                 l.cpu_seconds, 1e3 * l.change.position, l.change.position_metric.c_str(), l.change.velocity,
                 l.change.velocity_metric.c_str(), !l.half_ok ? "the rollout failed" : l.agreed ? "agreed" : "halving h");
  };
  // The folder is unfinished from here on (no summary.json) until the new results land; meanwhile the
  // checkpoint holds the best iterate, for --resume after a kill.
  begin_result_folder(args.out);
  const std::string checkpoint = args.out + "/checkpoint.json";
  settings.checkpoint = checkpoint;
  const ScenePlan plan = solve_scene(scene, settings, progress, on_level);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (stop_requested() && !args.quiet) std::fprintf(stderr, "fling solve: interrupted, writing the best iterate\n");
  if (plan.replay) print_replay_warning(*plan.replay);

  const ResultFolder folder = write_solve_folder(args.out, plan, args.every);
  std::remove(checkpoint.c_str());  // the folder is complete: summary.json is its mark
  if (folder.files.viewer_frame_stride > 1)
    std::fprintf(stderr, "fling: index.html shows every %d-th frame (and the last) of %zu: its size budget\n",
                 folder.files.viewer_frame_stride, plan.result.trajectory.states.size());
  const SolveResult& r = plan.result;
  const double seconds = r.log.empty() ? 0.0 : r.log.back().seconds;
  std::printf("%s: %s after %d iterations (%.2f s), objective %.6e (from %.6e); results in %s/\n",
              scene.spec.name.c_str(), std::string(to_string(r.status)).c_str(), r.iterations(), seconds, r.objective,
              r.log.empty() ? 0.0 : r.log.front().objective, args.out.c_str());
  for (const TaskMetric& m : plan.task) {
    if (m.kind == "target") std::printf("  %s at t = %.3f s: distance %.3e m\n", m.name.c_str(), m.time, m.distance);
    if (m.kind == "velocity") std::printf("  %s at t = %.3f s: speed %.3f m/s\n", m.name.c_str(), m.time, m.speed);
    if (m.kind == "placement")
      std::printf("  %s at t = %.3f s: mean distance %.4f m, max %.4f m\n", m.name.c_str(), m.time, m.distance, m.max_distance);
  }
  const JointLimitReport& jl = plan.joint_limits;
  std::printf("  joint limits: closest %.3f rad to a bound (%s), fastest %.0f%% of its velocity limit (%s)\n",
              jl.min_position_margin, jl.min_position_margin_joint.c_str(), 100 * jl.max_velocity_fraction,
              jl.max_velocity_joint.c_str());
  if (plan.exported) print_export(*plan.exported);
  if (plan.accuracy) print_accuracy(*plan.accuracy, plan.scene->spec.time_step);
  if (plan.refined) print_refined(*plan.refined);
  if (!is_converged(r.status)) set_exit_code(1);
}

}  // namespace

void add_solve(CLI::App& app) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* cmd = app.add_subcommand("solve", "Optimize the robot's joint trajectory for the scene's objective");
  cmd->add_option("scene", args->scene, "scene file (.json) with a robot and an objective (not with --resume)");
  cmd->add_option("--out,-o", args->out, "output folder")->capture_default_str();
  cmd->add_option("--resume", args->resume,
                  "continue the interrupted or killed solve whose output folder DIR holds a checkpoint.json (its "
                  "scene, solver and settings; the results go to DIR unless --out is given)");
  cmd->add_option("--solver", args->solver, "newton, ilqr, ddp or ipopt (direct collocation)")->capture_default_str();
  cmd->add_option("--ipopt-option", args->ipopt_options,
                  "an Ipopt option name=value (repeatable; after the scene's \"solver\": {\"ipopt\": {...}}), "
                  "e.g. hessian_approximation=limited-memory");
  cmd->add_flag("--ipopt-gradient-scaling", args->ipopt_gradient_scaling,
                "Ipopt: its gradient-based scaling instead of dividing g by the model's force scale");
  cmd->add_option("--ipopt-proximal", args->ipopt_proximal,
                  "Ipopt: start an adaptive proximal term rho*I on the Hessian at this rho (0: off; default: the "
                  "scene's \"solver\": {\"ipopt_proximal\": rho}, else off; see docs/collocation.md); also sets "
                  "mumps_pivtol=1e-2");
  cmd->add_option("--material", args->material,
                  "parameter file over the scene's material: `fling identify`'s identified.json (re-plan on identified material)");
  cmd->add_option("--initial", args->initial, "initial guess: a joint trajectory CSV (default: the scene's controls, or hold)");
  cmd->add_option("--max-iterations", args->max_iterations, "iteration cap");
  cmd->add_option("--hessian", args->hessian,
                  "Newton's Hessian: gauss_newton (Eq. 11), full (Eq. 10, exact), hybrid (exact where positive definite), "
                  "adaptive (Gauss-Newton until a step needs alpha <= 1/4 or decreases O by less than 1e-3 of it, then hybrid); "
                  "Ipopt's Hessian of the Lagrangian: gauss_newton (also for adaptive) or full (default: adaptive; "
                  "Ipopt: the scene's \"solver\": {\"ipopt_hessian\": ...}, else gauss_newton)");
  cmd->add_option("--refine", args->refine,
                  "also roll the plan out at h/N (the same joint trajectory, interpolated) and report its task "
                  "metrics: the time discretization's error (1: not)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--accuracy", args->accuracy,
                  "halve h until every task metric of the plan at h and at h/2 agrees within TOL (m; velocities 10*TOL "
                  "m/s), each level from the previous knots (default: the scene's \"solver\": {\"accuracy\": TOL}, else "
                  "one solve at the scene's h)");
  cmd->add_option("--accuracy-levels", args->accuracy_levels,
                  "the accuracy loop's most levels: h, h/2, ..., h/2^(N-1) (default: the scene's solver/accuracy_levels, "
                  "else 6)");
  cmd->add_option("--export-rate", args->export_rate,
                  "spline controls: write controls.csv and joint_trajectory.json at HZ, positions, velocities and "
                  "accelerations exact from the spline (default: the scene's solver/export_rate, else 10 samples per knot "
                  "interval)");
  cmd->add_option("--knot-spacing", args->knot_spacing,
                  "spline controls with knots every S seconds (a cubic B-spline; wins over the scene's "
                  "solver/controls/spline)");
  cmd->add_option("--every", args->every, "ParaView series: write every N-th frame (and the last); the CSVs and the "
                  "viewer keep all")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--quiet,-q", args->quiet, "no progress output");
  cmd->callback([args, cmd] {
    args->out_given = cmd->count("--out") > 0;
    run_solve(*args);
  });
}

}  // namespace fling::cli
