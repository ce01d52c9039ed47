// SPDX-License-Identifier: MIT
#include "fling/api/summary.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "fling/api/metrics_json.hpp"
#include "fling/core/build_info.hpp"

namespace fling {
namespace {

using nlohmann::json;

using api_detail::metrics_json;

void add_files(json& summary, const ResultFiles* files) {
  if (!files) return;
  for (const auto& [role, path] : files->paths) summary["files"][role] = path;
  if (files->viewer_frame_stride > 1) summary["viewer_frame_stride"] = files->viewer_frame_stride;
}

json replay_json(const ReplayCheck& c) {
  if (!c.ok) return {{"reproduced", false}, {"failed_step", c.failed_step}};
  return {{"reproduced", c.reproduced}, {"max_state_difference", c.max_state_difference}, {"objective", c.objective}};
}

json refined_json(const RefinedCheck& c) {
  json j = {{"factor", c.factor}, {"time_step", c.time_step}, {"ok", c.ok}};
  if (!c.ok) {
    j["failed_step"] = c.failed_step;
    return j;
  }
  j["max_state_difference"] = c.max_state_difference;
  j["task"] = metrics_json(c.task);
  return j;
}

json ipopt_json(const IpoptReport& r) {
  json j = {{"status", r.status},
            {"collocation_objective", r.collocation_objective},
            {"final_constraint_violation", r.final_violation},
            {"rollout_state_distance", r.rollout_state_distance},
            {"rollout", r.rollout},
            {"constraint_scaling", r.constraint_scaling},
            {"proximal_initial", r.proximal_initial},
            {"hessian", r.hessian}};
  json given = json::object();
  for (const auto& [name, value] : r.options) given[name] = value;
  j["options"] = given;
  return j;
}

json controls_json(const ScenePlan& plan) {
  if (!plan.spline) return {{"kind", "per_step"}};
  const MatX& K = plan.result.knots;
  json knots = json::array();
  for (Eigen::Index j = 0; j < K.rows(); ++j) {
    std::vector<double> row(static_cast<size_t>(K.cols()));
    for (Eigen::Index c = 0; c < K.cols(); ++c) row[static_cast<size_t>(c)] = K(j, c);
    knots.push_back(row);
  }
  return {{"kind", "spline"}, {"knot_spacing", plan.spline->knot_spacing()}, {"knots", K.rows()},
          {"free_control_points", knots}};
}

json accuracy_json(const AccuracyReport& a, double final_time_step) {
  json levels = json::array();
  for (const AccuracyLevel& l : a.levels)
    levels.push_back({{"time_step", l.time_step}, {"steps", l.steps}, {"status", std::string(to_string(l.status))},
                      {"iterations", l.iterations}, {"objective", l.objective}, {"seconds", l.seconds},
                      {"cpu_seconds", l.cpu_seconds}, {"task_at_h", metrics_json(l.at_h)},
                      {"task_at_half_h", metrics_json(l.at_half)}, {"half_h_rollout_ok", l.half_ok},
                      {"position_change", l.change.position}, {"velocity_change", l.change.velocity},
                      {"agreed", l.agreed}});
  return {{"tolerance", a.options.tolerance}, {"velocity_tolerance", a.options.velocity_factor * a.options.tolerance},
          {"reached", a.reached}, {"final_time_step", final_time_step}, {"levels", levels},
          {"extrapolated", metrics_json(a.extrapolated)}};
}

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json export_json(const ExportReport& e) {
  json joints = json::array();
  for (const SplineJointReport& j : e.joints)
    joints.push_back({{"joint", j.joint}, {"min_position", j.min_position}, {"max_position", j.max_position},
                      {"position_margin", finite_or_null(j.position_margin)}, {"peak_velocity", j.peak_velocity},
                      {"peak_velocity_time", j.peak_velocity_time}, {"velocity_limit", finite_or_null(j.velocity_limit)},
                      {"peak_acceleration", j.peak_acceleration}, {"peak_acceleration_time", j.peak_acceleration_time},
                      {"within_position_limits", j.within_position_limits},
                      {"within_velocity_limit", j.within_velocity_limit}});
  return {{"rate", e.rate}, {"samples", e.samples.times.size()}, {"joints", joints}, {"within_limits", e.within_limits()}};
}

}  // namespace

std::string solve_summary_json(const ScenePlan& plan, const ResultFiles* files) {
  const Scene& scene = *plan.scene;
  const SolveResult& r = plan.result;
  const std::string solver(to_string(plan.solver));
  json summary;
  if (plan.ipopt) summary["ipopt"] = ipopt_json(*plan.ipopt);
  if (plan.robust) {
    json variants = json::array();
    for (const RobustVariantReport& v : plan.robust->variants)
      variants.push_back({{"name", v.name}, {"ok", v.ok}, {"task_value", v.task_value}, {"task", metrics_json(v.task)}});
    summary["robust"] = {{"aggregate", plan.robust->aggregate}, {"sharpness", plan.robust->sharpness}, {"variants", variants}};
  }
  summary["scene"] = scene.spec.name;
  summary["scene_file"] = scene.spec.file;
  summary["solver"] = solver;
  summary["build"] = build_description();
  summary["linear_solver"] = std::string(scene.model->linear_solver_name());
  summary["initial_guess"] = plan.initial_guess;
  summary["status"] = std::string(to_string(r.status));
  summary["converged"] = is_converged(r.status);
  summary["objective"] = r.objective;
  summary["initial_objective"] = r.log.empty() ? 0.0 : r.log.front().objective;
  summary["iterations"] = r.iterations();
  const double seconds = r.log.empty() ? 0.0 : r.log.back().seconds;
  summary["seconds"] = seconds;
  summary["cpu_seconds"] = plan.cpu_seconds;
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
  // backward_pass = the Riccati sweep; rollout = the forward passes. Ipopt's time is its own.
  if (plan.solver == SolverKind::ipopt)
    summary["seconds_per_iteration"] = {{"total", seconds / iters}};
  else
    summary["seconds_per_iteration"] = {{"total", seconds / iters}, {"rollout", rollout / iters},
                                        {"derivatives", derivatives / iters},
                                        {plan.solver == SolverKind::newton ? "linear_solve" : "backward_pass", linear / iters}};
  if (plan.solver == SolverKind::ilqr || plan.solver == SolverKind::ddp)
    summary["seconds_per_iteration"]["f_x_f_u"] = transitions / iters;
  if (!r.log.empty())
    summary["final_constraint_violation"] = {{"max", r.log.back().constraint_violation},
                                             {"norm", r.log.back().constraint_violation_norm}};
  summary["rollouts"] = rollouts;
  std::vector<std::string> names = plan.term_names;  // term_values: the per-step terms, then the spline's
  names.insert(names.end(), plan.spline_term_names.begin(), plan.spline_term_names.end());
  json terms = json::object();
  for (size_t i = 0; i < r.term_values.size(); ++i) {
    const std::string name = i < names.size() ? names[i] : "term" + std::to_string(i);
    terms[name] = terms.value(name, 0.0) + r.term_values[i];
  }
  summary["terms"] = terms;
  summary["controls"] = controls_json(plan);
  if (plan.accuracy) summary["accuracy"] = accuracy_json(*plan.accuracy, scene.spec.time_step);
  if (plan.exported) summary["export"] = export_json(*plan.exported);
  summary["task"] = metrics_json(plan.task);
  const JointLimitReport& jl = plan.joint_limits;
  summary["joint_limits"] = {{"min_position_margin", jl.min_position_margin},
                             {"min_position_margin_joint", jl.min_position_margin_joint},
                             {"max_velocity_fraction", jl.max_velocity_fraction},
                             {"max_velocity_joint", jl.max_velocity_joint},
                             {"within_limits", jl.within_limits()}};
  if (plan.replay) {
    summary["replay"] = replay_json(*plan.replay);
    summary["plain_rollout_seconds"] = plan.replay->rollout_seconds;  // a timing: beside seconds, not in replay
  }
  if (plan.refined) summary["refined"] = refined_json(*plan.refined);
  add_files(summary, files);
  return summary.dump(2) + "\n";
}

std::string simulation_summary_json(const Scene& scene, const SceneSimulation& s, const ResultFiles* files) {
  const SceneSpec& spec = scene.spec;
  json summary;
  summary["status"] = s.status;
  if (s.blow_up_step >= 0) summary["blow_up_step"] = s.blow_up_step;
  if (!s.failure.empty()) summary["failure"] = s.failure;
  if (!s.explicit_euler) {
    const int done = s.steps_done();
    summary["newton_iterations"] = {{"total", s.newton_iterations},
                                    {"mean_per_step", done > 0 ? double(s.newton_iterations) / done : 0.0},
                                    {"max_per_step", s.max_newton_iterations}};
  }
  if (scene.has_robot()) summary["controls"] = s.controls_source;
  summary["scene"] = spec.name;
  summary["scene_file"] = spec.file;
  summary["integrator"] = s.explicit_euler ? "explicit_euler" : spec.scheme.name;
  summary["time_step"] = spec.time_step;
  summary["damping"] = spec.damping;
  summary["steps_requested"] = spec.steps;
  summary["steps_done"] = s.steps_done();
  summary["nodes"] = scene.mesh.num_nodes();
  summary["tets"] = scene.mesh.num_tets();
  summary["linear_solver"] = std::string(scene.model->linear_solver_name());
  summary["seconds"] = s.seconds;
  summary["ms_per_step"] = s.steps_done() > 0 ? 1e3 * s.seconds / s.steps_done() : 0.0;
  summary["equilibrium_iterations"] = scene.equilibrium_iterations;
  add_files(summary, files);
  return summary.dump(2) + "\n";
}

}  // namespace fling
