// SPDX-License-Identifier: MIT
#pragma once
/// What the sweep runs for each of the paper's figures (Figs. 3, 5, 8, 9), quick or full, and for "knots":
/// time per iteration against n_t with the knots fixed (issue #19: every solver linear in n_t).
#include <string>
#include <vector>

#include "solver_run.hpp"

namespace fling {

struct SweepPoint {
  std::string figure;  ///< fig3 | fig5 | fig8 | fig9 | knots
  std::string scene;   ///< file name in scenes/, without .json
  int steps = 0;       ///< n_t; 0 = the scene's own
  SolverSetting setting;
  double knot_spacing = 0;  ///< s; > 0: spline controls (the decision variables do not grow with n_t)
  /// fig3: a point that ran out of time or memory makes the larger n_t of the same scene and solver
  /// pointless; they are recorded as skipped.
  std::string series() const { return figure + "/" + scene + "/" + setting.solver; }
};

/// Command-line replacements of the plan's defaults (empty / 0: keep them), to run the analysis on other
/// scenes or horizons.
struct PlanOverrides {
  std::vector<std::string> scenes;  ///< fig3, fig5 and fig8 scenes (names in scenes/, without .json)
  std::vector<int> horizons;        ///< fig3's n_t
  int iterations = 0;               ///< every point's max_iterations
  std::vector<std::string> solvers;  ///< keep only these solvers' points
};

/// Every point of the figures in `figures` (e.g. {"fig3", "fig8"}), in run order.
std::vector<SweepPoint> sweep_plan(bool full, const std::vector<std::string>& figures, const PlanOverrides& overrides = {});

}  // namespace fling
