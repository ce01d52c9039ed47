// SPDX-License-Identifier: MIT
#pragma once
/// The solvers' small whip (the paper's Fig. 9 comparison, reduced): the rod of yumi_hanging_rod must bring
/// its tip to a point beside where it hangs at the last step, moving at a target velocity, with the paper's
/// joint-acceleration regularizer.
#include "fling/opt/problem.hpp"

namespace fling::testing {

/// h = 0.025 s, `steps` steps of `scheme`; the tip's mean at the last step 3 cm along +x and 1 cm up from
/// its start (w = 1e3), its velocity there (0.3, 0, 0) m/s (w = 1), joint acceleration w = 1e-4 per step.
Problem whip_problem(const BdfScheme& scheme, int steps);

}  // namespace fling::testing
