// SPDX-License-Identifier: MIT
#pragma once
/// Trial-to-trial correction of a plan on a plant (`fling correct`, Python's fling.correct()): after every trial
/// the corrector sees only what is measured (execute_plan's observations, with the plant's noise), and updates
/// the plan with the model's derivatives at the current plan — a Levenberg–Marquardt step on
///   Φ(U + δ) ≈ ½‖e + J δ‖² + R(U + δ),
/// e the measured task residuals, J = dr/dU the model's (task_residual_jacobian), R the objective's other
/// terms (joint regularizers, soft limits, maximized velocities, with their Gauss–Newton curvature). The step is
/// taken on the next trial and kept only when that trial's measured Φ decreased (else the next trial tries a
/// step from the same plan held to `shrink` × the rejected one's norm, λ raised until it fits). Positions stay within the URDF's joint limits.
#include <functional>
#include <vector>

#include "fling/api/execute_plan.hpp"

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
  /// s ≥ 0: every trial's command goes to the plant this much early (advanced(): a known tracking delay).
  double lead = 0;
  void validate() const;  ///< InputError naming the setting
};

struct CorrectionTrial {
  int trial = 0;            ///< 0: the plan as given (open loop)
  MatX controls;            ///< the plan this trial ran (#steps × n_c)
  bool accepted = true;     ///< its measured Φ decreased (trial 0: always)
  double lambda = 0;        ///< relative λ of the step that made this plan (trial 0: none)
  double step_norm = 0;     ///< ‖δU‖ of that step, rad
  double radius = 0;        ///< the trust radius it was held to (0: none)
  PlantRun run;             ///< the plant's motion, the truth and the measurements
  VecX expected_residual;   ///< what the corrector's linear model expected this trial to measure (trial ≥ 1)
  std::vector<double> measured_miss;   ///< per observation: ‖measured − reference‖ (m, or m/s)
  std::vector<double> true_miss;       ///< the same without noise
  std::vector<double> predicted_miss;  ///< the model's own miss for this plan
  std::vector<double> expected_miss;   ///< from expected_residual (trial ≥ 1)
  double measured_objective = 0;       ///< Φ = ½‖e‖² + R(U)
  double max_position_miss = 0;        ///< the largest measured target/placement miss, m
};

struct PlanCorrection {
  std::vector<TaskObservation> observations;
  Plant plant;
  std::vector<CorrectionTrial> trials;
  int best_trial = 0;  ///< the last accepted trial: its plan is the corrected one
  double lead = 0;     ///< CorrectSettings::lead
  double cpu_seconds = 0;
};

/// InputError for a scene without robot, objective or observable task term, a spline-controls scene, bad
/// settings, or U0 of the wrong size.
PlanCorrection correct_plan(const Scene& scene, const MatX& U0, const PlantSpec& plant, const CorrectSettings& settings,
                            const std::function<void(const CorrectionTrial&)>& on_trial = {});

/// The folder: trial_<k>/controls.csv and joint_trajectory.json for every trial, trials.csv (one row per trial:
/// misses measured / true / predicted / expected, Φ, λ, accepted), miss_per_trial.svg, the best trial's plant
/// motion as a simulation folder (index.html, …) with its plan as controls.csv, summary.json last. Returns its text.
std::string write_correction_folder(const std::string& dir, const Scene& scene, const PlanCorrection& correction);

}  // namespace fling
