// SPDX-License-Identifier: MIT
#include "fling/physics/gravity_energy.hpp"

namespace fling {

GravityEnergy::GravityEnergy(VecX node_masses, const Vec3& acceleration) : force_(3 * node_masses.size()) {
  for (Eigen::Index i = 0; i < node_masses.size(); ++i) force_.segment<3>(3 * i) = node_masses[i] * acceleration;
}

double GravityEnergy::value(const VecX& x, const VecX& /*anchors*/) const { return -force_.dot(x); }

void GravityEnergy::add_gradient(const VecX& /*x*/, const VecX& /*anchors*/, VecX& g) const { g -= force_; }

}  // namespace fling
