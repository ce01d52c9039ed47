// SPDX-License-Identifier: MIT
#pragma once
/// A trajectory-optimization problem (Section III): the step model, the robot points that carry the
/// anchors (a_i = a(u_i), Eq. 3), the fixed start (history and u_{−1}), the horizon, and the objective terms.
/// The decision variables are the joint values U (row i = u_i, n × n_c); every iterate is a rollout.
#include <memory>
#include <string>
#include <vector>

#include "fling/opt/objective_term.hpp"
#include "fling/opt/spline/control_spline.hpp"
#include "fling/opt/spline/spline_term.hpp"
#include "fling/robot/robot_points.hpp"
#include "fling/sim/rollout.hpp"

namespace fling {

struct Problem {
  std::shared_ptr<const StepModel> model;
  std::shared_ptr<const RobotPoints> points;
  History initial_history;  ///< x_0, x_{−1}, …
  VecX initial_controls;    ///< u_{−1}, n_c
  /// u_{−2} for a start in motion (a re-plan from mid-motion); empty: the robot at rest before the start.
  VecX control_before_start;
  int num_steps = 0;        ///< n
  std::vector<std::shared_ptr<const ObjectiveTerm>> terms;
  std::vector<std::string> term_names;  ///< optional, parallel to `terms`, for reports
  /// Spline controls (opt/spline/): null for one control per step. With a spline the decision variables are
  /// its knots K (m × n_c), U = B K + F at this problem's steps (step_samples), and the spline terms are
  /// evaluated on the spline itself (their values do not depend on h).
  std::shared_ptr<const ControlSpline> spline;
  std::vector<std::shared_ptr<const SplineTerm>> spline_terms;
  std::vector<std::string> spline_term_names;  ///< parallel to `spline_terms`

  int num_controls() const { return points->num_controls(); }
  int num_dofs() const { return model->system().num_dofs(); }
  double time_step() const { return model->time_step(); }
};

/// The anchors a(u_i) of every step (n entries).
std::vector<VecX> control_anchors(const Problem& problem, const MatX& U);

/// The rollout for controls U; with `keep_step_data`, each step keeps its factorization of the exact
/// ∂g/∂x_{i+1} at its solution, for the derivatives, in step data taken from `recycled` where it has some
/// (RolloutOptions::recycled; without it, the one scratch the steps are solved in comes from there).
Trajectory simulate(const Problem& problem, const MatX& U, bool keep_step_data,
                    std::vector<StepData>* recycled = nullptr);

/// Gives `traj`, simulated for U without step data, the step data `simulate` with keep_step_data gives
/// (factor_trajectory): false when a step's matrix is not positive definite, and `traj` fails there.
bool keep_step_data(const Problem& problem, const MatX& U, Trajectory& traj, std::vector<StepData>* recycled = nullptr);

/// What objective terms read of (trajectory, U). Valid while `traj` and `U` live.
TrajectoryRef trajectory_ref(const Problem& problem, const Trajectory& traj, const MatX& U);

/// Σ of the terms' values, and each term's value in `per_term` if given.
double objective_value(const Problem& problem, const TrajectoryRef& t, std::vector<double>* per_term = nullptr);

}  // namespace fling
