// SPDX-License-Identifier: MIT
#pragma once
/// The Newton solver's test problem: the YuMi-carried pendulum (robot_systems.hpp) must bring its bob to a
/// point offset from where it ends when the arm holds still, with a small control-smoothing term.
#include <vector>

#include "fling/opt/problem.hpp"

namespace fling::testing {

/// BDF2, h = 0.02 s, `steps` steps; a node target (w = 1e3) at the final step and test_control_term(k, 0,
/// smoothing, 0) on every step. With `reference`, the held-still rollout's states. `cable_transition` is the
/// cable's δ (0: the plain C¹ quadratic).
Problem pendulum_problem(int steps, const Vec3& target_offset, double smoothing, std::vector<VecX>* reference = nullptr,
                         double cable_transition = 0.0);

/// The arm held still at the initial configuration (n × n_c).
MatX hold_controls(const Problem& p);

}  // namespace fling::testing
