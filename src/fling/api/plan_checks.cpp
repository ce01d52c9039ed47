// SPDX-License-Identifier: MIT
#include "fling/api/plan_checks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fling/core/stopwatch.hpp"
#include "fling/opt/spline/knot_objective.hpp"
#include "fling/opt/spline/spline_samples.hpp"
#include "fling/scene/refined_scene.hpp"

namespace fling {
namespace {

/// The largest coordinate difference between two state sequences, `fine` sampled every `stride` states.
double max_difference(const std::vector<VecX>& coarse, const std::vector<VecX>& fine, size_t stride) {
  double difference = 0;
  for (size_t k = 0; k < coarse.size() && k * stride < fine.size(); ++k)
    difference = std::max(difference, (fine[k * stride] - coarse[k]).lpNorm<Eigen::Infinity>());
  return difference;
}

}  // namespace

ReplayCheck replay_check(const Problem& problem, const SolveResult& result) {
  const auto start = Clock::now();
  const Trajectory replay = simulate(problem, result.controls, false);
  ReplayCheck c;
  c.rollout_seconds = seconds_since(start);
  c.ok = replay.ok();
  if (!c.ok) {
    c.failed_step = replay.failed_step;
    return c;
  }
  c.max_state_difference = max_difference(result.trajectory.states, replay.states, 1);
  c.objective = objective_value(problem, trajectory_ref(problem, replay, result.controls));
  if (problem.spline) c.objective += spline_terms_value(problem, result.knots);
  c.reproduced = c.max_state_difference <= 1e-6;
  return c;
}

RefinedCheck refined_check(const Scene& scene, const MatX& controls, const std::vector<VecX>& states, int factor,
                           const ControlSpline* spline, const MatX* knots) {
  const Scene fine = build_scene(refined_spec(scene.spec, factor));
  const MatX fine_controls = spline ? sample(step_samples(*spline, fine.spec.time_step, fine.spec.steps), *spline, *knots)
                                    : refined_controls(scene, controls, factor);
  const Trajectory t = rollout(*fine.model, fine.initial_history, fine.step_anchors(&fine_controls));
  RefinedCheck c;
  c.factor = factor;
  c.time_step = fine.spec.time_step;
  c.ok = t.ok();
  if (!c.ok) {
    c.failed_step = t.failed_step;
    return c;
  }
  c.max_state_difference = max_difference(states, t.states, static_cast<size_t>(factor));
  c.task = task_metrics(fine, t.states);
  return c;
}

JointLimitReport joint_limit_report(const Scene& scene, const MatX& controls) {
  const ControlLimits limits = controlled_limits(*scene.robot);
  const std::vector<std::string> joints = controlled_names(*scene.robot);
  JointLimitReport r;
  r.min_position_margin = std::numeric_limits<double>::infinity();
  VecX previous = scene.initial_controls;
  for (Eigen::Index i = 0; i < controls.rows(); ++i) {
    const VecX u = controls.row(i).transpose();
    for (Eigen::Index j = 0; j < u.size(); ++j) {
      const double margin = std::min(u[j] - limits.lower[j], limits.upper[j] - u[j]);
      if (margin < r.min_position_margin) r.min_position_margin = margin, r.min_position_margin_joint = joints[j];
      const double ratio = std::abs(u[j] - previous[j]) / scene.spec.time_step / limits.velocity[j];
      if (ratio > r.max_velocity_fraction) r.max_velocity_fraction = ratio, r.max_velocity_joint = joints[j];
    }
    previous = u;
  }
  return r;
}

}  // namespace fling
