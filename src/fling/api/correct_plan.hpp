// SPDX-License-Identifier: MIT
#pragma once
/// Trial-to-trial correction of a plan on a simulated plant (`fling correct --plant`, Python's fling.correct()):
/// a loop over the same TrialCorrector a robot's throws drive one call at a time (`fling correct --state DIR
/// --measured TRIAL`): every trial runs the next plan on the plant and records only what is measured (the
/// plant's observations, with its noise).
#include <functional>
#include <vector>

#include "fling/api/corrector_files.hpp"
#include "fling/api/execute_plan.hpp"
#include "fling/controller/trial_corrector.hpp"

namespace fling {

/// One trial as the corrector saw it, with the plant's side of it (the truth a robot would not report).
struct CorrectionTrial : TrialRecord {
  PlantRun run;                   ///< the plant's motion, the truth and the measurements
  std::vector<double> true_miss;  ///< per observation, the miss without noise
};

struct PlanCorrection {
  std::vector<TaskObservation> observations;
  Plant plant;
  std::vector<CorrectionTrial> trials;
  CorrectorState state;  ///< the corrector's at the end
  int best_trial = 0;    ///< the last accepted trial: its plan is the corrected one
  double lead = 0;       ///< CorrectSettings::lead
  double cpu_seconds = 0;
};

/// InputError for a scene without robot, objective or observable task term, a spline-controls scene, bad
/// settings, U0 of the wrong size, or a plan that fails on the plant at once. `on_trial` sees every trial and
/// the corrector's state after it (e.g. to keep it on disk: write_corrector_state).
PlanCorrection correct_plan(const Scene& scene, const MatX& U0, const PlantSpec& plant, const CorrectSettings& settings,
                            const std::function<void(const CorrectionTrial&, const CorrectorState&)>& on_trial = {});

/// The folder: trial_<k>/controls.csv and joint_trajectory.json for every trial, trials.csv (one row per trial:
/// misses measured / true / predicted / expected, Φ, λ, accepted), miss_per_trial.svg, the best trial's plant
/// motion as a simulation folder (index.html, …) with its plan as controls.csv, summary.json last. Returns its text.
std::string write_correction_folder(const std::string& dir, const Scene& scene, const PlanCorrection& correction);

}  // namespace fling
