// SPDX-License-Identifier: MIT
#pragma once
/// Accuracy-controlled solves (`fling solve --accuracy TOL`): converge at h, roll the plan out at h/2; while a
/// task metric changes by more than TOL, halve h and solve again from the same decision variables. Velocity
/// metrics are the scheme's own velocity (second order for BDF2) at both h and h/2, whatever the objective's
/// velocity terms use: a backward difference changes by ≈ (h/4)·acceleration between h and h/2, which at the
/// whip's hit stalled at 0.02–0.04 m/s however small h got (docs/experiments.md). (With spline
/// controls the knots do not change with h, so the warm start is exact). The solver of each level is the
/// caller's (a callback), so this loop does not depend on which one runs.
#include <functional>
#include <string>
#include <vector>

#include "fling/opt/problem.hpp"
#include "fling/opt/solve_result.hpp"
#include "fling/scene/scene.hpp"
#include "fling/scene/scene_problem.hpp"

namespace fling {

struct AccuracyOptions {
  double tolerance = 1e-3;      ///< TOL, m: target distances and placements
  double velocity_factor = 10;  ///< velocities agree within velocity_factor·TOL, m/s (0.01 m/s for 1 mm)
  int max_levels = 6;           ///< h, h/2, …, h/2^(max_levels−1)
  /// Throws InputError naming `field` (e.g. "--accuracy" or "/solver/accuracy") and the value.
  void validate(const std::string& file, const std::string& field) const;
};

/// How much two lists of the same metrics (task_metrics of the same scene at two time steps) differ.
struct MetricChange {
  double position = 0;  ///< the largest |Δ| of a target distance or a placement's mean or max distance, m
  double velocity = 0;  ///< the largest |Δ| of a speed (or speed along its direction), m/s
  std::string position_metric, velocity_metric;  ///< which ones
  bool within(const AccuracyOptions& o) const {
    return position <= o.tolerance && velocity <= o.velocity_factor * o.tolerance;
  }
};
MetricChange metric_change(const std::vector<TaskMetric>& a, const std::vector<TaskMetric>& b);

/// A continuous-time estimate of each metric by Richardson extrapolation of the same plan rolled out at h
/// (`coarse`, states x_0…x_n) and h/2 (`fine`, x_0…x_{2n}): positions p_∞ = p_{h/2} + (p_{h/2} − p_h)/(2^q − 1)
/// with q the scheme's order (BDF1: 1, BDF2: 2), velocities the same with the scheme's own velocity
/// (BdfScheme::b, of order q; task_metrics' VelocityEstimate::scheme); then the metrics of p_∞ and v_∞.
std::vector<TaskMetric> extrapolated_metrics(const Scene& coarse, const std::vector<VecX>& coarse_states,
                                             const Scene& fine, const std::vector<VecX>& fine_states);

/// One level: the solve at h and the same plan at h/2.
struct AccuracyLevel {
  double time_step = 0;
  int steps = 0;
  SolveStatus status = SolveStatus::max_iterations;
  int iterations = 0;
  double objective = 0;
  double seconds = 0;      ///< wall time of the level's solve and check
  double cpu_seconds = 0;  ///< process CPU time of the level
  std::vector<TaskMetric> at_h, at_half;
  bool half_ok = true;  ///< the rollout at h/2 succeeded
  MetricChange change;
  bool agreed = false;
};

struct AccuracyResult {
  std::vector<AccuracyLevel> levels;
  bool reached = false;    ///< the last level's metrics agreed within the tolerance
  Scene scene;             ///< the last level's scene (its h)
  SolveResult solve;       ///< the last level's result
  Scene half_scene;        ///< the last level's h/2 scene
  std::vector<VecX> half_states;  ///< the plan rolled out there
  std::vector<TaskMetric> extrapolated;  ///< from the last level's h and h/2 (extrapolated_metrics)
};

/// Solves `problem` of `scene` (level `level`: h/2^level) from `initial` (knots K for spline controls, else U).
/// Must return the best iterate (and its knots with a spline).
using LevelSolver =
    std::function<SolveResult(const Scene& scene, const Problem& problem, const MatX& initial, int level)>;

/// Called when the loop goes on to another level: the levels done so far and that level's initial decision —
/// what a checkpoint needs to continue there (`resume_levels`).
using NextLevelCallback = std::function<void(const std::vector<AccuracyLevel>& done, const MatX& next_initial)>;

/// The accuracy loop from `scene` (level 0, its own h) and `initial`. on_level is called after each level.
/// Levels continue from the previous one's best knots (spline) or its controls interpolated to the new steps.
/// With `resume_levels` (a checkpoint's levels done; empty: none yet), the loop continues at level
/// resume_levels->size(), whose scene it builds from `scene` as the loop does, from `initial` (that level's
/// initial decision, or the solver's iterate when `solve` resumes one): the same levels, bit for bit, as the
/// uninterrupted loop. A resumed level's seconds count from the resume.
AccuracyResult solve_to_accuracy(const Scene& scene, const MatX& initial, const AccuracyOptions& options,
                                 const LevelSolver& solve, const std::function<void(const AccuracyLevel&)>& on_level = {},
                                 const NextLevelCallback& on_next_level = {},
                                 const std::vector<AccuracyLevel>* resume_levels = nullptr);

}  // namespace fling
