// SPDX-License-Identifier: MIT
#pragma once
/// `fling solve` on a scene with a "robust" section: Newton on the RobustProblem (scene/robust_scene.hpp), and
/// every variant's task metrics at the plan. iLQR/DDP and Ipopt refuse it: their per-stage dynamics are one
/// model's (a robust DDP would stack the variants' states into one augmented state; not done).
#include <string>
#include <vector>

#include "fling/scene/scene_problem.hpp"

namespace fling {

struct RobustVariantReport {
  std::string name;
  bool ok = false;
  double task_value = 0;  ///< T_v at the plan
  std::vector<TaskMetric> task;
};

struct RobustReport {
  std::string aggregate;  ///< "mean" or "smooth_max"
  double sharpness = 0;
  std::vector<RobustVariantReport> variants;
};

}  // namespace fling
