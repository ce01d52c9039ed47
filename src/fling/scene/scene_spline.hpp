// SPDX-License-Identifier: MIT
#pragma once
/// The scene's control spline ("solver": {"controls": {"spline": {"knot_spacing": Δ}}}), validated against
/// its horizon and time step.
#include "fling/opt/spline/control_spline.hpp"
#include "fling/scene/scene.hpp"

namespace fling {

/// The spline over the scene's horizon T = n·h from its initial configuration u_{−1}. Requires
/// scene.spec.solver.spline and a robot.
/// @throws InputError naming the file, the knot_spacing field and its value when Δ ≤ 0, when Δ < h (knots
///         between two steps' samples would be seen by none: the problem would be singular), or when the
///         spline has fewer than 4 free knots (m = ⌈T/Δ⌉ < 4: with the first three control points fixed by
///         the start at rest, no knot interval's cubic would be free).
ControlSpline scene_spline(const Scene& scene);

/// The least number of free knots a spline needs (see scene_spline).
constexpr int kMinimumFreeKnots = 4;

}  // namespace fling
