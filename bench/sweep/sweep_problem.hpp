// SPDX-License-Identifier: MIT
#pragma once
/// A scene's optimization problem at another horizon: the scene's duration is kept and h = T / n_t, so
/// "final"-step objective terms stay at the end of the motion and the task is the same at every n_t.
#include <string>

#include "fling/opt/objective.hpp"
#include "fling/scene/scene_problem.hpp"

namespace fling {

struct SweepProblem {
  std::string name;  ///< the scene's name
  Scene scene;
  Objective objective;
  Problem problem;
  MatX initial_controls;  ///< U0 (n_t × n_c): the scene's joint trajectory, or its start held
  int n_t = 0, n_s = 0, n_c = 0;
  int n_k = 0;  ///< spline knots (0: per-step controls)
  int n_z = 0;  ///< the DDP augmented state (Eq. 28), the widest stage's #z
  double time_step = 0;
};

/// `steps` ≤ 0 keeps the scene's own n_t and h; `knot_spacing` > 0 makes the controls a spline with knots
/// that far apart (the decision variables do not grow with n_t; U0 the knots closest to the scene's
/// joint trajectory). Throws InputError as load_scene does (e.g. a "time" term off the new step grid).
SweepProblem make_sweep_problem(const std::string& scene_path, int steps, double knot_spacing = 0);

}  // namespace fling
