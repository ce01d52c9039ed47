// SPDX-License-Identifier: MIT
#pragma once
/// Trial-to-trial correction of a plan from what is measured after each throw, one trial per call: the
/// corrector's memory between throws is a CorrectorState (what `fling correct --state DIR` keeps on disk), so a
/// robot in a lab and a simulated plant drive the same steps. After every trial the plan is updated with the
/// model's derivatives at the current plan — a Levenberg–Marquardt step on
///   Φ(U + δ) ≈ ½‖e + J δ‖² + R(U + δ),
/// e the measured task residuals, J = dr/dU the model's (task_residual_jacobian), R the objective's other
/// terms (joint regularizers, soft limits, maximized velocities, with their Gauss–Newton curvature). The step is
/// taken on the next trial and kept only when that trial's measured Φ decreased (else the next trial tries a
/// step from the same plan held to `shrink` × the rejected one's norm, λ raised until it fits). Positions stay
/// within the URDF's joint limits.
#include <string>
#include <vector>

#include "fling/robot/robot_model.hpp"
#include "fling/scene/scene.hpp"
#include "fling/scene/scene_problem.hpp"
#include "fling/scene/task_observations.hpp"

namespace fling {

struct CorrectSettings {
  int trials = 3;             ///< correction trials after the open-loop one (≥ 1)
  double lambda = 1e-6;       ///< initial λ relative to the mean |diagonal| of the Gauss–Newton Hessian (> 0)
  double lambda_factor = 10;  ///< λ ÷ after an accepted trial (> 1)
  /// After a rejected trial the next step is held to this fraction of the rejected one's norm (a trust region on
  /// ‖δU‖, λ raised until the step fits: Moré–Hebden), in (0, 1). Each trial is a throw: a ×10 λ per rejection
  /// can take several throws to shorten the step enough, the radius does it in one.
  double shrink = 0.25;
  /// Stop early once every target and placement miss measured is at most this (m); 0: run every trial.
  double tolerance = 0;
  /// s ≥ 0: every trial's command goes to the robot this much early (advanced(): a known tracking delay).
  double lead = 0;
  /// Hz: what is sent to the robot (joint_trajectory.json, command.csv) is sampled at its controller's rate; 0:
  /// at the plan's steps.
  double rate = 0;
  void validate() const;  ///< InputError naming the setting
};

/// One trial as the corrector knows it: the plan it ran, the step that made it, what was measured.
struct TrialRecord {
  int trial = 0;           ///< 0: the plan as given (open loop)
  MatX controls;           ///< #steps × n_c
  double lambda = 0;       ///< relative λ of the step that made this plan (trial 0: none)
  double step_norm = 0;    ///< ‖δU‖ of that step, rad
  double radius = 0;       ///< the trust radius it was held to (0: none)
  VecX expected_residual;  ///< what the linear model expects this trial to measure (trial ≥ 1)
  // Filled when the trial's measurement is recorded:
  bool ok = false;          ///< a measurement came (false: the throw failed, or the model's rollout did)
  bool accepted = false;    ///< its measured Φ decreased (trial 0: always, when ok)
  std::vector<VecX> measured;  ///< per observation, as observe() gives it
  VecX residual;               ///< √w (measured − reference), stacked
  double measured_objective = 0;     ///< Φ = ½‖e‖² + R(U)
  std::vector<double> measured_miss;   ///< per observation: ‖measured − reference‖ (m, or m/s)
  std::vector<double> predicted_miss;  ///< the model's own miss for this plan
  std::vector<double> expected_miss;   ///< from expected_residual (trial ≥ 1)
  double max_position_miss = 0;        ///< the largest measured target/placement miss, m
};

/// Everything the corrector carries from one throw to the next.
struct CorrectorState {
  std::vector<TrialRecord> trials;  ///< measured so far, in order
  TrialRecord next;                 ///< the plan to run next (trial = trials.size()); unused once finished
  bool finished = false;            ///< no next plan: every trial ran, or the tolerance was reached
  int best_trial = -1;              ///< the last accepted trial (its plan is the corrected one); −1: none yet
  double lambda = 0;                ///< the next step's relative λ
  double radius = 0;                ///< the trust radius on ‖δU‖ after a rejected trial; 0: none
};

class TrialCorrector {
 public:
  /// InputError for a scene without robot, objective or observable task term, a spline-controls scene, or bad
  /// settings.
  TrialCorrector(const Scene& scene, const CorrectSettings& settings);

  /// The first state: trial 0 runs U0 as given. InputError for U0 of the wrong size.
  CorrectorState start(const MatX& U0) const;
  /// Takes what was measured on `state.next` (one value per observation, in observations()' order; an empty
  /// list: the throw failed) and makes the next plan. InputError naming `source` for a measurement of the
  /// wrong count or size, a non-finite value, a finished state or a failed open-loop trial.
  void record(CorrectorState& state, const std::vector<VecX>& measured, const std::string& source) const;

  const std::vector<TaskObservation>& observations() const { return observations_; }
  const CorrectSettings& settings() const { return settings_; }
  const Problem& problem() const { return problem_; }

 private:
  const Scene& scene_;
  CorrectSettings settings_;
  Objective objective_;
  Problem problem_;
  std::vector<TaskObservation> observations_;
  ControlLimits limits_;
};

/// Per observation: ‖observed − reference‖ of the residuals `residual` (stacked as measured_residuals gives them).
std::vector<double> observation_misses(const std::vector<TaskObservation>& observations, const VecX& residual);

}  // namespace fling
