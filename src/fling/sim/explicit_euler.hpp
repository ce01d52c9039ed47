// SPDX-License-Identifier: MIT
#pragma once
/// Explicit Euler, the paper's Eq. 2 — here only to show that it blows up on stiff elastic meshes:
///   v_{i+1} = v_i − h (M⁻¹ ∇W(x_i, a_i) + ζ v_i),   x_{i+1} = x_i + h v_i   (ζ: mass-proportional damping).
#include <vector>

#include "fling/physics/mechanical_system.hpp"

namespace fling {

struct ExplicitEulerResult {
  std::vector<VecX> states;  ///< x_0 … up to the last finite state
  bool blew_up = false;      ///< a state became non-finite, or an element inverted
  int blow_up_step = -1;
};

/// anchors[i] are the anchor points used by step i; v0 the initial velocity (#dofs); damping ζ in 1/s.
ExplicitEulerResult explicit_euler_rollout(const MechanicalSystem& system, const VecX& x0, const VecX& v0,
                                           const std::vector<VecX>& anchors, double h, double damping = 0.0);

}  // namespace fling
