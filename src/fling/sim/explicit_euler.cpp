// SPDX-License-Identifier: MIT
#include "fling/sim/explicit_euler.hpp"

#include <cmath>

namespace fling {

ExplicitEulerResult explicit_euler_rollout(const MechanicalSystem& system, const VecX& x0, const VecX& v0,
                                           const std::vector<VecX>& anchors, double h, double damping) {
  ExplicitEulerResult result;
  const VecX inv_mass = system.mass_diagonal().cwiseInverse();
  VecX x = x0, v = v0, g(x0.size());
  result.states.push_back(x);
  for (size_t i = 0; i < anchors.size(); ++i) {
    system.gradient(x, anchors[i], g);
    const VecX x_next = x + h * v;
    v -= h * (inv_mass.cwiseProduct(g) + damping * v);
    x = x_next;
    if (!x.allFinite() || !v.allFinite() || !std::isfinite(system.energy(x, anchors[i]))) {
      result.blew_up = true;
      result.blow_up_step = static_cast<int>(i);
      break;
    }
    result.states.push_back(x);
  }
  return result;
}

}  // namespace fling
