// SPDX-License-Identifier: MIT
#pragma once
/// The objective of a joint trajectory, each term, and dO/dU by the adjoint — what `fling evaluate` and
/// Python's fling.evaluate() print or return, so users can check the derivatives from outside.
#include <string>
#include <utility>
#include <vector>

#include "fling/scene/scene.hpp"

namespace fling {

struct ControlsEvaluation {
  bool ok = false;      ///< the rollout succeeded
  std::string failure;  ///< else why
  double objective = 0;
  std::vector<std::pair<std::string, double>> terms;  ///< by name, in the objective's order (same names summed)
  MatX gradient;        ///< dO/dU, #steps × n_c (with_gradient only)
  std::vector<VecX> states;  ///< the rollout, x_0 … x_k
};

/// InputError when the scene has no robot or objective, or `controls` is not #steps × n_c.
ControlsEvaluation evaluate_controls(const Scene& scene, const MatX& controls, bool with_gradient);

}  // namespace fling
