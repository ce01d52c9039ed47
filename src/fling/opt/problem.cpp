// SPDX-License-Identifier: MIT
#include "fling/opt/problem.hpp"

namespace fling {

std::vector<VecX> control_anchors(const Problem& problem, const MatX& U) {
  RobotPointsData data(*problem.points);
  std::vector<VecX> anchors(U.rows());
  for (Eigen::Index i = 0; i < U.rows(); ++i) {
    robot_points_forward(*problem.points, U.row(i).transpose(), data);
    anchors[i] = data.a;
  }
  return anchors;
}

Trajectory simulate(const Problem& problem, const MatX& U, bool keep_step_data, std::vector<StepData>* recycled) {
  RolloutOptions options;
  options.keep_step_data = keep_step_data;
  options.recycled = recycled;
  return rollout(*problem.model, problem.initial_history, control_anchors(problem, U), options);
}

bool keep_step_data(const Problem& problem, const MatX& U, Trajectory& traj, std::vector<StepData>* recycled) {
  return factor_trajectory(*problem.model, control_anchors(problem, U), traj, recycled);
}

TrajectoryRef trajectory_ref(const Problem& problem, const Trajectory& traj, const MatX& U) {
  TrajectoryRef t;
  t.states = &traj.states;
  t.state_before_start = traj.initial_history.size() > 1 ? &traj.initial_history[1] : &traj.initial_history[0];
  t.controls = &U;
  t.initial_controls = &problem.initial_controls;
  t.control_before_start = &problem.control_before_start;
  t.time_step = problem.time_step();
  return t;
}

double objective_value(const Problem& problem, const TrajectoryRef& t, std::vector<double>* per_term) {
  double sum = 0.0;
  if (per_term) per_term->clear();
  for (const auto& term : problem.terms) {
    const double v = term->value(t);
    sum += v;
    if (per_term) per_term->push_back(v);
  }
  return sum;
}

}  // namespace fling
