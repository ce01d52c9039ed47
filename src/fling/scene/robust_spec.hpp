// SPDX-License-Identifier: MIT
#pragma once
/// The scene's "robust" section: the plan is optimized over several model variants at once (the same
/// controls on each), docs/robustness.md. No JSON here.
#include <string>
#include <vector>

#include "fling/opt/robust/robust_problem.hpp"
#include "fling/scene/scene_overrides.hpp"

namespace fling {

struct RobustSpec {
  std::vector<SceneOverrides> variants;  ///< at least one; an empty override object is the nominal model
  RobustAggregate aggregate = RobustAggregate::mean;
  /// smooth_max: β of (1/β) log((1/V) Σ_v exp(β T_v)), 1/(objective unit), > 0; → max as β → ∞, → mean as β → 0.
  double sharpness = 10.0;
  std::string where = "/robust";
};

}  // namespace fling
