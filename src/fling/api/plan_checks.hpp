// SPDX-License-Identifier: MIT
#pragma once
/// What a plan is checked against after a solve: a fresh replay of its controls, the same joint trajectory at a
/// finer time step, and the robot's joint limits.
#include <string>
#include <vector>

#include "fling/opt/problem.hpp"
#include "fling/opt/solve_result.hpp"
#include "fling/scene/scene.hpp"
#include "fling/scene/scene_problem.hpp"

namespace fling {

/// The controls replayed by a fresh rollout (as `fling simulate` or a robot would run them, each step from its
/// usual start): does it reproduce the solver's states?
struct ReplayCheck {
  bool ok = false;          ///< the replay's rollout succeeded
  int failed_step = -1;     ///< else where it failed
  bool reproduced = false;  ///< states within 1e-6 m of the solver's (the step tolerance gives ≈ 1e-13)
  double max_state_difference = 0;  ///< m
  double objective = 0;             ///< O of the replay (with a spline's terms)
  double rollout_seconds = 0;       ///< wall time of the replay's rollout: one plain simulation of the plan
};
ReplayCheck replay_check(const Problem& problem, const SolveResult& result);

/// The plan at h/factor (refined_scene.hpp): a fresh rollout of the same joint trajectory, interpolated, with
/// the task metrics there and the largest difference from the plan's states at the common times.
struct RefinedCheck {
  int factor = 2;
  double time_step = 0;  ///< s, of the refined rollout
  bool ok = false;
  int failed_step = -1;
  double max_state_difference = 0;  ///< m
  std::vector<TaskMetric> task;
};
/// A spline plan (`spline` and its free `knots`) is sampled exactly at the finer steps; per-step controls are
/// interpolated linearly.
RefinedCheck refined_check(const Scene& scene, const MatX& controls, const std::vector<VecX>& states, int factor,
                           const ControlSpline* spline = nullptr, const MatX* knots = nullptr);

/// The trajectory against the URDF's limits: the smallest distance to a position bound (rad or m) and the
/// largest |velocity| as a fraction of the velocity limit (backward differences, from u before t = 0).
struct JointLimitReport {
  double min_position_margin = 0;
  std::string min_position_margin_joint;
  double max_velocity_fraction = 0;
  std::string max_velocity_joint;
  bool within_limits() const { return min_position_margin >= 0 && max_velocity_fraction <= 1; }
};
JointLimitReport joint_limit_report(const Scene& scene, const MatX& controls);

}  // namespace fling
