// SPDX-License-Identifier: MIT
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "fling/core/error.hpp"
#include "fling/core/interrupt.hpp"
#include "fling/opt/ddp_solver.hpp"
#ifdef FLING_WITH_IPOPT
#include "fling/opt/collocation/ipopt_solver.hpp"
#endif
#include "fling/opt/newton_solver.hpp"
#include "fling/io/csv.hpp"
#include "fling/io/joint_trajectory_json.hpp"
#include "fling/opt/spline/knot_objective.hpp"
#include "fling/opt/spline/spline_export.hpp"
#include "fling/scene/accuracy_solve.hpp"
#include "fling/scene/refined_scene.hpp"
#include "fling/scene/scene_problem.hpp"
#include "results.hpp"

namespace fling::cli {
namespace {

struct SolveArgs {
  std::string scene;
  std::string out = "out/solve";
  std::string solver = "newton";
  std::string initial;
  int max_iterations = -1;
  std::optional<std::string> hessian;  ///< else Newton's adaptive, or the scene's solver/ipopt_hessian
  std::vector<std::string> ipopt_options;  ///< "name=value", after the scene's
  bool ipopt_gradient_scaling = false;
  std::optional<double> ipopt_proximal;  ///< else the scene's solver/ipopt_proximal
  int refine = 2;  ///< also roll the plan out at h/refine (≤ 1: not)
  std::optional<double> accuracy;      ///< else the scene's solver/accuracy; unset: one solve at the scene's h
  std::optional<double> export_rate;   ///< Hz, else the scene's solver/export_rate, else 10 per knot interval
  std::optional<double> knot_spacing;  ///< s: spline controls with this spacing (wins over the scene's)
  bool quiet = false;
};

void write_convergence_csv(const std::string& path, const std::vector<IterationLog>& log) {
  std::ofstream f(path);
  if (!f) throw InputError(path, "", "", "cannot write the convergence log");
  f << "iteration,objective,gradient_norm,lambda,alpha,rollouts,seconds,rollout_seconds,derivative_seconds,solve_seconds,"
       "transition_seconds,constraint_violation,constraint_violation_norm,dual_infeasibility,exact_hessian\n";
  f.precision(17);
  for (const IterationLog& l : log)
    f << l.iteration << ',' << l.objective << ',' << l.gradient_norm << ',' << l.lambda << ',' << l.alpha << ','
      << l.rollouts << ',' << l.seconds << ',' << l.rollout_seconds << ',' << l.derivative_seconds << ','
      << l.solve_seconds << ',' << l.transition_seconds << ',' << l.constraint_violation << ','
      << l.constraint_violation_norm << ',' << l.dual_infeasibility << ',' << int(l.exact_hessian) << '\n';
}

/// The controls replayed by a fresh rollout (as `fling simulate` or a robot would run them, each step from
/// its usual start): does it reproduce the solver's states? DDP's forward pass starts each step from the
/// nominal state, so near a fold of a step (a sheet about to buckle, two nearby equilibria) the replay can
/// land on the other branch or fail. Prints a warning when it does.
nlohmann::json replay_check(const Problem& problem, const SolveResult& r) {
  const Trajectory replay = simulate(problem, r.controls, false);
  nlohmann::json j;
  if (!replay.ok()) {
    j = {{"reproduced", false}, {"failed_step", replay.failed_step}};
    std::fprintf(stderr, "  warning: a fresh rollout of these controls fails at step %d: the trajectory passes a step "
                 "with several nearby solutions (likely a fold)\n", replay.failed_step);
    return j;
  }
  double difference = 0;
  for (size_t k = 0; k < replay.states.size() && k < r.trajectory.states.size(); ++k)
    difference = std::max(difference, (replay.states[k] - r.trajectory.states[k]).lpNorm<Eigen::Infinity>());
  const double objective = objective_value(problem, trajectory_ref(problem, replay, r.controls));
  const bool reproduced = difference <= 1e-6;  // m; the step tolerance gives ≈ 1e-13 (measured)
  j = {{"reproduced", reproduced}, {"max_state_difference", difference}, {"objective", objective}};
  if (!reproduced)
    std::fprintf(stderr, "  warning: a fresh rollout of these controls differs by %.3e m (objective %.6e): the "
                 "trajectory passes a step with several nearby solutions (likely a fold)\n", difference, objective);
  return j;
}

nlohmann::json metrics_json(const std::vector<TaskMetric>& metrics) {
  nlohmann::json out = nlohmann::json::array();
  for (const TaskMetric& m : metrics) {
    nlohmann::json j = {{"name", m.name}, {"kind", m.kind}, {"step", m.step}, {"time", m.time}};
    if (m.kind == "target") j["distance"] = m.distance;
    if (m.kind == "placement") j["mean_distance"] = m.distance, j["max_distance"] = m.max_distance;
    if (m.kind == "velocity") j["speed"] = m.speed, j["speed_along"] = m.speed_along;
    out.push_back(j);
  }
  return out;
}

/// The plan at h/factor (refined_scene.hpp): a fresh rollout of the same joint trajectory, interpolated, with
/// the task metrics there and the largest difference from the solver's states at the common times.
nlohmann::json refined_check(const Scene& scene, const Problem& problem, const SolveResult& r, int factor) {
  const Scene fine = build_scene(refined_spec(scene.spec, factor));
  // A spline plan is sampled exactly at the finer steps; per-step controls are interpolated linearly.
  const MatX controls =
      problem.spline ? sample(step_samples(*problem.spline, fine.spec.time_step, fine.spec.steps), *problem.spline, r.knots)
                     : refined_controls(scene, r.controls, factor);
  const Trajectory t = rollout(*fine.model, fine.initial_history, fine.step_anchors(&controls));
  nlohmann::json j = {{"factor", factor}, {"time_step", fine.spec.time_step}, {"ok", t.ok()}};
  if (!t.ok()) {
    j["failed_step"] = t.failed_step;
    return j;
  }
  double difference = 0;
  for (size_t k = 0; k < r.trajectory.states.size(); ++k)
    difference = std::max(difference, (t.states[k * factor] - r.trajectory.states[k]).lpNorm<Eigen::Infinity>());
  j["max_state_difference"] = difference;
  j["task"] = metrics_json(task_metrics(fine, t.states));
  return j;
}

/// One line of a refined check for the console.
void print_refined(const nlohmann::json& j) {
  std::printf("  at h/%d (the same joint trajectory): ", j["factor"].get<int>());
  if (!j["ok"].get<bool>()) {
    std::printf("the rollout fails at step %d\n", j["failed_step"].get<int>());
    return;
  }
  std::printf("states differ by up to %.3e m", j["max_state_difference"].get<double>());
  for (const auto& m : j["task"]) {
    const std::string kind = m["kind"];
    if (kind == "target") std::printf("; %s %.2f mm", m["name"].get<std::string>().c_str(), 1e3 * m["distance"].get<double>());
    if (kind == "placement")
      std::printf("; %s mean %.2f / max %.2f mm", m["name"].get<std::string>().c_str(),
                  1e3 * m["mean_distance"].get<double>(), 1e3 * m["max_distance"].get<double>());
  }
  std::printf("\n");
}

#ifdef FLING_WITH_IPOPT
/// The scene's "solver/ipopt" options, then the command line's (later ones win in Ipopt).
IpoptSolverOptions ipopt_options(const SolveArgs& args, const Scene& scene) {
  IpoptSolverOptions o;
  o.scale_by_force = !args.ipopt_gradient_scaling;
  o.proximal.initial = args.ipopt_proximal.value_or(scene.spec.solver.ipopt_proximal);
  // Newton's switching variants have no collocation counterpart; adaptive (Newton's default) means Gauss–Newton.
  const std::string hessian = args.hessian.value_or(scene.spec.solver.ipopt_exact_hessian ? "full" : "gauss_newton");
  FLING_CHECK(hessian == "gauss_newton" || hessian == "full" || hessian == "adaptive", args.scene, "--hessian", hessian,
              "Ipopt takes gauss_newton (the paper's) or full (the exact Hessian of the Lagrangian)");
  o.hessian = hessian == "full" ? CollocationHessian::exact : CollocationHessian::gauss_newton;
  for (const SolverOptionSpec& s : scene.spec.solver.ipopt) o.options.push_back({s.name, s.value, args.scene, s.field});
  // --max-iterations wins over the scene's "ipopt": {"max_iter": ...} (options set later win in Ipopt).
  if (args.max_iterations >= 0)
    o.options.push_back({"max_iter", std::to_string(args.max_iterations), "", "--max-iterations"});
  for (const std::string& text : args.ipopt_options) {
    const size_t eq = text.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("", "--ipopt-option", text, "expected name=value, e.g. --ipopt-option tol=1e-9");
    o.options.push_back({text.substr(0, eq), text.substr(eq + 1), "", "--ipopt-option"});
  }
  validate_ipopt_options(o.options);  // fail before any simulation
  return o;
}
#endif

void run_solve(const SolveArgs& args) {
  SceneSpec spec = read_scene(args.scene);
  if (args.knot_spacing) spec.solver.spline = SplineSpec{*args.knot_spacing, "--knot-spacing"};
  Scene scene = build_scene(spec);
  Problem problem = build_problem(scene, scene_objective(scene));
  std::optional<AccuracyOptions> accuracy;
  if (args.accuracy || scene.spec.solver.accuracy) {
    accuracy = AccuracyOptions{};
    accuracy->tolerance = args.accuracy.value_or(scene.spec.solver.accuracy.value_or(0));
    accuracy->validate(args.scene, args.accuracy ? "--accuracy" : "/solver/accuracy");
    FLING_CHECK(args.solver != "ipopt", args.scene, "--accuracy", std::to_string(accuracy->tolerance),
                "accuracy-controlled solves run Newton, iLQR or DDP");
  }
  const std::optional<double> export_rate = args.export_rate ? args.export_rate : scene.spec.solver.export_rate;
  if (export_rate) {
    const std::string field = args.export_rate ? "--export-rate" : "/solver/export_rate";
    FLING_CHECK(*export_rate > 0, args.scene, field, std::to_string(*export_rate), "the export rate must be > 0 (Hz)");
    FLING_CHECK(problem.spline != nullptr, args.scene, field, std::to_string(*export_rate),
                "a robot-rate export needs spline controls (solver/controls/spline or --knot-spacing)");
  }
  FLING_CHECK(args.solver == "newton" || args.solver == "ilqr" || args.solver == "ddp" || args.solver == "ipopt",
              args.scene, "--solver", args.solver, "unknown solver (newton, ilqr, ddp, ipopt)");
#ifdef FLING_WITH_IPOPT
  const IpoptSolverOptions ipopt = args.solver == "ipopt" ? ipopt_options(args, scene) : IpoptSolverOptions{};
#else
  FLING_CHECK(args.solver != "ipopt", args.scene, "--solver", args.solver, "this fling was built without Ipopt (FLING_WITH_IPOPT=OFF)");
#endif
  bool held = false;
  MatX U0 = scene_controls(scene, args.initial, held);  // the initial guess: the scene's controls, or hold
  if (problem.spline)  // the knots closest to it (exact when holding)
    U0 = held ? problem.spline->held_knots() : fit_knots(problem_step_samples(problem), *problem.spline, U0);
  NewtonSolverOptions options;
  IlqrOptions ilqr;
  ilqr.second_order = args.solver == "ddp";
  if (args.max_iterations >= 0)
    options.max_iterations = ilqr.max_iterations = args.max_iterations;
  else if (scene.spec.solver.max_iterations)
    options.max_iterations = ilqr.max_iterations = *scene.spec.solver.max_iterations;
  const std::string hessian = args.hessian.value_or("adaptive");
  FLING_CHECK(hessian == "gauss_newton" || hessian == "full" || hessian == "hybrid" || hessian == "adaptive",
              args.scene, "--hessian", hessian, "expected gauss_newton, full, hybrid or adaptive");
  options.hessian = hessian == "full"       ? NewtonHessian::full
                    : hessian == "hybrid"   ? NewtonHessian::hybrid
                    : hessian == "adaptive" ? NewtonHessian::adaptive
                                            : NewtonHessian::gauss_newton;
  if (!args.quiet)
    std::fprintf(stderr, "fling solve: %s — %s, %d %s × %d joints = %d variables, %d nodes; initial guess: %s\n",
                 scene.spec.name.c_str(), args.solver.c_str(), static_cast<int>(U0.rows()),
                 problem.spline ? "knots" : "steps", problem.num_controls(),
                 static_cast<int>(U0.size()), scene.mesh.num_nodes(),
                 held                  ? "hold the initial configuration"
                 : args.initial.empty() ? "the scene's controls"
                                        : args.initial.c_str());
  const auto progress = [&](const IterationLog& l) {
    if (args.quiet) return;
    if (args.solver == "ipopt") {  // collocation: the iterates violate the dynamics until convergence
      std::fprintf(stderr, "  iter %3d  O = %.6e  max|g| = %.3e N  |g| = %.3e N  inf_du = %.3e  alpha = %.3g  lambda = %.1e  %.2f s\n",
                   l.iteration, l.objective, l.constraint_violation, l.constraint_violation_norm, l.dual_infeasibility,
                   l.alpha, l.lambda, l.seconds);
      return;
    }
    const double per = l.iteration > 0 ? l.seconds / l.iteration : 0.0;
    std::fprintf(stderr, "  iter %3d  O = %.6e  |dO/dU| = %.3e  lambda = %.1e  alpha = %.3g%s  rollouts %2d  %.2f s",
                 l.iteration, l.objective, l.gradient_norm, l.lambda, l.alpha, l.exact_hessian ? " (exact H)" : "",
                 l.rollouts, l.seconds);
    if (l.iteration > 0) std::fprintf(stderr, "  (%.2f s/iter, at most %.0f s more)", per, per * (options.max_iterations - l.iteration));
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
  const std::clock_t cpu_start = std::clock();
  nlohmann::json summary;
  SolveResult r;
  if (accuracy) {
    // Halve h until the plan's task metrics at h and h/2 agree; each level from the previous one's knots.
    const auto solve_level = [&](const Scene& s, const Problem& p, const MatX& initial) {
      if (!args.quiet)
        std::fprintf(stderr, "fling solve: level h = %.6g s, %d steps\n", s.spec.time_step, s.spec.steps);
      return args.solver == "newton" ? solve_newton(p, initial, options, progress) : solve_ilqr(p, initial, ilqr, progress);
    };
    const auto on_level = [&](const AccuracyLevel& l) {
      if (args.quiet) return;
      std::fprintf(stderr, "  level h = %.6g s: %s after %d iterations, %.1f CPU s; change at h/2 %.3f mm (%s), %.4f m/s (%s): %s\n",
                   l.time_step, std::string(to_string(l.status)).c_str(), l.iterations, l.cpu_seconds, 1e3 * l.change.position,
                   l.change.position_metric.c_str(), l.change.velocity, l.change.velocity_metric.c_str(),
                   !l.half_ok ? "the rollout failed" : l.agreed ? "agreed" : "halving h");
    };
    AccuracyResult a = solve_to_accuracy(scene, U0, *accuracy, solve_level, on_level);
    nlohmann::json levels = nlohmann::json::array();
    for (const AccuracyLevel& l : a.levels)
      levels.push_back({{"time_step", l.time_step}, {"steps", l.steps}, {"status", std::string(to_string(l.status))},
                        {"iterations", l.iterations}, {"objective", l.objective}, {"seconds", l.seconds},
                        {"cpu_seconds", l.cpu_seconds}, {"task_at_h", metrics_json(l.at_h)},
                        {"task_at_half_h", metrics_json(l.at_half)}, {"half_h_rollout_ok", l.half_ok},
                        {"position_change", l.change.position}, {"velocity_change", l.change.velocity},
                        {"agreed", l.agreed}});
    summary["accuracy"] = {{"tolerance", accuracy->tolerance},
                           {"velocity_tolerance", accuracy->velocity_factor * accuracy->tolerance},
                           {"reached", a.reached}, {"final_time_step", a.scene.spec.time_step},
                           {"levels", levels}, {"extrapolated", metrics_json(a.extrapolated)}};
    scene = std::move(a.scene);
    problem = build_problem(scene, scene_objective(scene));
    r = std::move(a.solve);
  } else if (args.solver == "newton") {
    r = solve_newton(problem, U0, options, progress);
  } else if (args.solver == "ipopt") {
#ifdef FLING_WITH_IPOPT
    IpoptResult ir = solve_ipopt(problem, U0, ipopt, progress);
    r = std::move(ir.solve);
    // Ipopt's own (X, U) against the single-shooting rollout of its controls: equal at convergence.
    summary["ipopt"] = {{"status", ir.ipopt_status},
                        {"collocation_objective", ir.collocation_objective},
                        {"final_constraint_violation", ir.final_violation},
                        {"rollout_state_distance", ir.rollout_state_distance},
                        {"rollout", r.trajectory.ok() ? "ok" : r.trajectory.failure_message(problem.time_step())},
                        {"constraint_scaling", ipopt.scale_by_force ? "force_scale" : "gradient-based"},
                        {"proximal_initial", ipopt.proximal.initial},
                        {"hessian", ipopt.hessian == CollocationHessian::exact ? "exact" : "gauss_newton"}};
    nlohmann::json given = nlohmann::json::object();
    for (const IpoptOption& o : ipopt.options) given[o.name] = o.value;
    summary["ipopt"]["options"] = given;
#endif
  } else {
    r = solve_ilqr(problem, U0, ilqr, progress);
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (stop_requested() && !args.quiet) std::fprintf(stderr, "fling solve: interrupted, writing the best iterate\n");
  // Process CPU time (all threads): on a shared machine more repeatable than wall time.
  const double cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;

  summary["scene"] = scene.spec.name;
  summary["scene_file"] = args.scene;
  summary["solver"] = args.solver;
  summary["status"] = std::string(to_string(r.status));
  summary["converged"] = is_converged(r.status);
  summary["objective"] = r.objective;
  summary["initial_objective"] = r.log.empty() ? 0.0 : r.log.front().objective;
  summary["iterations"] = r.iterations();
  const double seconds = r.log.empty() ? 0.0 : r.log.back().seconds;
  summary["seconds"] = seconds;
  summary["cpu_seconds"] = cpu_seconds;
  double rollout = 0, derivatives = 0, linear = 0, transitions = 0;
  int rollouts = 0;
  for (const IterationLog& l : r.log) {
    rollout += l.rollout_seconds;
    derivatives += l.derivative_seconds;
    linear += l.solve_seconds;
    transitions += l.transition_seconds;
    rollouts += l.rollouts;
  }
  const int iters = std::max(1, r.iterations());
  // Newton: derivatives = S and the Gauss–Newton Hessian, linear_solve = the dense Cholesky; iLQR/DDP:
  // derivatives = the linearization and the gradient, of which f_x_f_u = Eq. 30 for every stage;
  // backward_pass = the Riccati sweep; rollout = the forward passes.
  if (args.solver == "ipopt")  // Ipopt's time is its own (evaluations, KKT factorizations): no split
    summary["seconds_per_iteration"] = {{"total", seconds / iters}};
  else
    summary["seconds_per_iteration"] = {{"total", seconds / iters}, {"rollout", rollout / iters},
                                        {"derivatives", derivatives / iters},
                                        {args.solver == "newton" ? "linear_solve" : "backward_pass", linear / iters}};
  if (args.solver == "ilqr" || args.solver == "ddp") summary["seconds_per_iteration"]["f_x_f_u"] = transitions / iters;
  if (!r.log.empty())
    summary["final_constraint_violation"] = {{"max", r.log.back().constraint_violation},
                                             {"norm", r.log.back().constraint_violation_norm}};
  summary["rollouts"] = rollouts;
  nlohmann::json terms = nlohmann::json::object();
  std::vector<std::string> names = problem.term_names;  // term_values: the per-step terms, then the spline's
  names.insert(names.end(), problem.spline_term_names.begin(), problem.spline_term_names.end());
  for (size_t i = 0; i < r.term_values.size() && i < names.size(); ++i)
    terms[names[i]] = terms.value(names[i], 0.0) + r.term_values[i];
  if (problem.spline) {
    nlohmann::json knots = nlohmann::json::array();
    for (Eigen::Index j = 0; j < r.knots.rows(); ++j) {
      std::vector<double> row(r.knots.cols());
      for (Eigen::Index c = 0; c < r.knots.cols(); ++c) row[c] = r.knots(j, c);
      knots.push_back(row);
    }
    summary["controls"] = {{"kind", "spline"}, {"knot_spacing", problem.spline->knot_spacing()},
                           {"knots", r.knots.rows()}, {"free_control_points", knots}};
  } else {
    summary["controls"] = {{"kind", "per_step"}};
  }
  summary["terms"] = terms;
  summary["task"] = metrics_json(task_metrics(scene, r.trajectory.states));
  {
    // The trajectory against the URDF's limits: the smallest distance to a position bound (rad or m) and
    // the largest |velocity| as a fraction of the velocity limit (backward differences, u_{−1} first).
    const ControlLimits limits = controlled_limits(*scene.robot);
    const std::vector<std::string> joints = controlled_names(*scene.robot);
    double position_margin = std::numeric_limits<double>::infinity(), velocity_ratio = 0;
    std::string position_joint, velocity_joint;
    VecX previous = scene.initial_controls;
    for (Eigen::Index i = 0; i < r.controls.rows(); ++i) {
      const VecX u = r.controls.row(i).transpose();
      for (Eigen::Index j = 0; j < u.size(); ++j) {
        const double margin = std::min(u[j] - limits.lower[j], limits.upper[j] - u[j]);
        if (margin < position_margin) position_margin = margin, position_joint = joints[j];
        const double ratio = std::abs(u[j] - previous[j]) / scene.spec.time_step / limits.velocity[j];
        if (ratio > velocity_ratio) velocity_ratio = ratio, velocity_joint = joints[j];
      }
      previous = u;
    }
    summary["joint_limits"] = {{"min_position_margin", position_margin}, {"min_position_margin_joint", position_joint},
                               {"max_velocity_fraction", velocity_ratio}, {"max_velocity_joint", velocity_joint},
                               {"within_limits", position_margin >= 0 && velocity_ratio <= 1}};
  }
  // Ipopt's trajectory already is that rollout (summary ipopt.rollout_state_distance compares it with the
  // collocation states); a failed rollout has nothing to compare.
  if (args.solver != "ipopt" && r.trajectory.ok()) summary["replay"] = replay_check(problem, r);
  if (args.refine > 1 && r.trajectory.ok()) summary["refined"] = refined_check(scene, problem, r, args.refine);
  write_results(args.out, scene, r.trajectory.states, r.controls, "solve", r.log, summary);
  std::optional<std::vector<JointLimitReport>> exported;
  if (problem.spline) {
    // The robot-rate export replaces the per-step controls.csv and joint_trajectory.json: positions, velocities
    // and accelerations of the spline itself, checked against the URDF's limits.
    const double rate = export_rate.value_or(default_export_rate(*problem.spline));
    const SampledJointTrajectory e = sample_joint_trajectory(*problem.spline, r.knots, rate);
    JointTrajectory jt;
    jt.joint_names = controlled_names(*scene.robot);
    jt.times = e.times;
    jt.positions = e.positions;
    write_joint_trajectory_csv(args.out + "/controls.csv", jt);
    write_ros_joint_trajectory_json(args.out + "/joint_trajectory.json", jt, e.velocities, e.accelerations,
                                    scene.robot->links.front());
    exported = joint_limit_report(e, controlled_limits(*scene.robot), jt.joint_names);
    nlohmann::json joints = nlohmann::json::array();
    bool within = true;
    for (const JointLimitReport& j : *exported) {
      joints.push_back({{"joint", j.joint}, {"min_position", j.min_position}, {"max_position", j.max_position},
                        {"position_margin", std::isfinite(j.position_margin) ? nlohmann::json(j.position_margin) : nlohmann::json(nullptr)},
                        {"peak_velocity", j.peak_velocity}, {"peak_velocity_time", j.peak_velocity_time},
                        {"velocity_limit", std::isfinite(j.velocity_limit) ? nlohmann::json(j.velocity_limit) : nlohmann::json(nullptr)},
                        {"peak_acceleration", j.peak_acceleration}, {"peak_acceleration_time", j.peak_acceleration_time},
                        {"within_position_limits", j.within_position_limits},
                        {"within_velocity_limit", j.within_velocity_limit}});
      within = within && j.within_position_limits && j.within_velocity_limit;
    }
    summary["export"] = {{"rate", rate}, {"samples", e.times.size()}, {"joints", joints}, {"within_limits", within}};
  }
  write_convergence_csv(args.out + "/convergence.csv", r.log);
  if (!r.feedback_gains.empty()) {
    // K_i: n_c × #z per step (z the augmented state of Eq. 28), one row per (step, controlled joint).
    std::ofstream f(args.out + "/feedback_gains.csv");
    f.precision(17);
    const std::vector<std::string> joints = controlled_names(*scene.robot);
    f << "step,joint,K...\n";
    for (size_t i = 0; i < r.feedback_gains.size(); ++i)
      for (Eigen::Index j = 0; j < r.feedback_gains[i].rows(); ++j) {
        f << i << ',' << joints[j];
        for (Eigen::Index c = 0; c < r.feedback_gains[i].cols(); ++c) f << ',' << r.feedback_gains[i](j, c);
        f << '\n';
      }
    summary["files"]["feedback_gains"] = args.out + "/feedback_gains.csv";
  }
  summary["files"]["convergence"] = args.out + "/convergence.csv";
  std::ofstream(args.out + "/summary.json") << summary.dump(2) << "\n";
  std::printf("%s: %s after %d iterations (%.2f s), objective %.6e (from %.6e); results in %s/\n",
              scene.spec.name.c_str(), std::string(to_string(r.status)).c_str(), r.iterations(), seconds, r.objective,
              summary["initial_objective"].get<double>(), args.out.c_str());
  for (const TaskMetric& m : task_metrics(scene, r.trajectory.states)) {
    if (m.kind == "target") std::printf("  %s at t = %.3f s: distance %.3e m\n", m.name.c_str(), m.time, m.distance);
    if (m.kind == "velocity") std::printf("  %s at t = %.3f s: speed %.3f m/s\n", m.name.c_str(), m.time, m.speed);
    if (m.kind == "placement")
      std::printf("  %s at t = %.3f s: mean distance %.4f m, max %.4f m\n", m.name.c_str(), m.time, m.distance, m.max_distance);
  }
  const auto& jl = summary["joint_limits"];
  std::printf("  joint limits: closest %.3f rad to a bound (%s), fastest %.0f%% of its velocity limit (%s)\n",
              jl["min_position_margin"].get<double>(), jl["min_position_margin_joint"].get<std::string>().c_str(),
              100 * jl["max_velocity_fraction"].get<double>(), jl["max_velocity_joint"].get<std::string>().c_str());
  if (exported) {
    const auto& e = summary["export"];
    const auto fastest = std::max_element(exported->begin(), exported->end(), [](const auto& a, const auto& b) {
      return a.peak_velocity / a.velocity_limit < b.peak_velocity / b.velocity_limit;
    });
    std::printf("  exported %d samples at %.4g Hz (exact spline rates): fastest %s at %.0f%% of its velocity limit, %s the URDF limits\n",
                e["samples"].get<int>(), e["rate"].get<double>(), fastest->joint.c_str(),
                100 * fastest->peak_velocity / fastest->velocity_limit, e["within_limits"].get<bool>() ? "within" : "BEYOND");
  }
  if (summary.contains("accuracy")) {
    const auto& a = summary["accuracy"];
    std::printf("  accuracy %.3g m: %s at h = %.6g s after %zu levels; extrapolated to continuous time:", a["tolerance"].get<double>(),
                a["reached"].get<bool>() ? "reached" : "NOT reached", a["final_time_step"].get<double>(), a["levels"].size());
    for (const auto& m : a["extrapolated"]) {
      const std::string kind = m["kind"];
      if (kind == "target") std::printf(" %s %.3f mm;", m["name"].get<std::string>().c_str(), 1e3 * m["distance"].get<double>());
      if (kind == "velocity") std::printf(" %s %.4f m/s;", m["name"].get<std::string>().c_str(), m["speed"].get<double>());
      if (kind == "placement") std::printf(" %s mean %.3f mm;", m["name"].get<std::string>().c_str(), 1e3 * m["mean_distance"].get<double>());
    }
    std::printf("\n");
  }
  if (summary.contains("refined")) print_refined(summary["refined"]);
  if (!is_converged(r.status)) set_exit_code(1);
}

}  // namespace

void add_solve(CLI::App& app) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* cmd = app.add_subcommand("solve", "Optimize the robot's joint trajectory for the scene's objective");
  cmd->add_option("scene", args->scene, "scene file (.json) with a robot and an objective")->required();
  cmd->add_option("--out,-o", args->out, "output folder")->capture_default_str();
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
  cmd->add_option("--initial", args->initial, "initial guess: a joint trajectory CSV (default: the scene's controls, or hold)");
  cmd->add_option("--max-iterations", args->max_iterations, "iteration cap");
  cmd->add_option("--hessian", args->hessian,
                  "Newton's Hessian: gauss_newton (Eq. 11), full (Eq. 10, exact), hybrid (exact where positive definite), "
                  "adaptive (Gauss-Newton until a step needs alpha <= 1/4, then hybrid); "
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
  cmd->add_option("--export-rate", args->export_rate,
                  "spline controls: write controls.csv and joint_trajectory.json at HZ, positions, velocities and "
                  "accelerations exact from the spline (default: the scene's solver/export_rate, else 10 samples per knot interval)");
  cmd->add_option("--knot-spacing", args->knot_spacing,
                  "spline controls with knots every S seconds (a cubic B-spline; wins over the scene's solver/controls/spline)");
  cmd->add_flag("--quiet,-q", args->quiet, "no progress output");
  cmd->callback([args] { run_solve(*args); });
}

}  // namespace fling::cli
