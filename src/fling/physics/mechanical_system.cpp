// SPDX-License-Identifier: MIT
#include "fling/physics/mechanical_system.hpp"

#include <cmath>
#include <limits>

namespace fling {

VecX MechanicalSystem::mass_diagonal() const {
  VecX m(num_dofs());
  for (int i = 0; i < num_nodes(); ++i) m.segment<3>(3 * i).setConstant(node_mass[i]);
  return m;
}

double MechanicalSystem::energy(const VecX& x, const VecX& anchors) const {
  double sum = 0.0;
  for (const auto& term : terms) {
    const double e = term->value(x, anchors);
    if (!std::isfinite(e)) return std::numeric_limits<double>::infinity();
    sum += e;
  }
  return sum;
}

void MechanicalSystem::gradient(const VecX& x, const VecX& anchors, VecX& g) const {
  g.setZero(num_dofs());
  for (const auto& term : terms) term->add_gradient(x, anchors, g);
}

double MechanicalSystem::energy_and_gradient(const VecX& x, const VecX& anchors, VecX& g) const {
  g.setZero(num_dofs());
  double sum = 0.0;
  for (const auto& term : terms) {
    const double e = term->add_value_and_gradient(x, anchors, g);
    if (!std::isfinite(e)) return std::numeric_limits<double>::infinity();
    sum += e;
  }
  return sum;
}

void MechanicalSystem::anchor_second_contractions(const VecX& x, const VecX& anchors, const VecX& lambda, MatX& d2_aa,
                                                  MatX& d2_xa) const {
  d2_aa.setZero(3 * num_anchors, 3 * num_anchors);
  d2_xa.setZero(num_dofs(), 3 * num_anchors);
  for (const auto& term : terms) term->add_anchor_second_contractions(x, anchors, lambda, d2_aa, d2_xa);
}

}  // namespace fling
