// SPDX-License-Identifier: MIT
#pragma once
/// A plan checked at a finer time step: the same scene with h/f and f·n steps, driven by the plan's joint
/// trajectory interpolated linearly between its samples. A solver's trajectory carries the time
/// discretization's error (O(h²) for BDF2); the refined rollout measures how much of the task survives
/// a better approximation of the physics, and whether the rollout depends on the step at all: where a
/// step's incremental potential has two minima (M/h² too weak against a buckling sheet's negative stiffness),
/// the coarse rollout can switch between them under a 1e-8 rad change of the controls, the refined one not.
#include "fling/scene/scene.hpp"

namespace fling {

/// `spec` with time step h/factor and factor·n steps; every objective term given by a step index k reads
/// step factor·k (the same time); "time" and "final" terms are unchanged. factor ≥ 1.
SceneSpec refined_spec(const SceneSpec& spec, int factor);

/// The refined scene's controls (factor·n × n_c): the joint trajectory through u before t = 0 (the scene's
/// initial configuration) and u_i at t_{i+1} = (i + 1)h (row i of `controls`), sampled at (j + 1)h/factor.
MatX refined_controls(const Scene& scene, const MatX& controls, int factor);

}  // namespace fling
