// SPDX-License-Identifier: MIT
#pragma once
#include "fling/physics/energy_term.hpp"

namespace fling {

/// E_g(x) = −Σ_i m_i γ·x_i for the gravitational acceleration γ (m/s²). Linear: no Hessian entries.
class GravityEnergy final : public EnergyTerm {
 public:
  /// @param node_masses #nodes, kg; @param acceleration γ, m/s² (e.g. (0, 0, −9.81))
  GravityEnergy(VecX node_masses, const Vec3& acceleration);

  std::string_view name() const override { return "gravity"; }
  double value(const VecX& x, const VecX& anchors) const override;
  void add_gradient(const VecX& x, const VecX& anchors, VecX& g) const override;
  void hessian_pattern(std::vector<SparseEntry>&) const override {}
  void hessian_values(const VecX&, const VecX&, HessianMode, double*) const override {}
  void hessian_directional_values(const VecX&, const VecX&, const VecX&, double*) const override {}

 private:
  VecX force_;  ///< m_i γ per coordinate (#nodes·3), N
};

}  // namespace fling
