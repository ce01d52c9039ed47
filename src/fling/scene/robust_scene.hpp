// SPDX-License-Identifier: MIT
#pragma once
/// A scene's "robust" section as a RobustProblem: one built scene per variant (the scene with the variant's
/// overrides, its own initial equilibrium) whose problem holds the task terms (targets, velocities,
/// placements), and the joint terms once.
#include <memory>
#include <vector>

#include "fling/opt/robust/robust_problem.hpp"
#include "fling/scene/scene.hpp"
#include "fling/scene/scene_problem.hpp"

namespace fling {

struct RobustScene {
  std::vector<std::shared_ptr<const Scene>> scenes;  ///< per variant
  RobustProblem problem;
};

/// InputError when the scene has no "robust" section, no task term, spline controls, or a variant's overrides
/// do not fit it.
RobustScene build_robust_scene(const Scene& scene);

/// The robust problem of `scene` as if its robust section listed `variants` (for tests and tools).
RobustScene build_robust_scene(const Scene& scene, const RobustSpec& robust);

}  // namespace fling
