// SPDX-License-Identifier: MIT
#pragma once
/// The mechanical system (a model: fixed after set-up): nodes with lumped masses, the potential-energy
/// terms W = Σ_k W_k(x, a) acting on them, the number of anchor points the terms read, and the optional viscous
/// material dampings.
#include <memory>
#include <vector>

#include "fling/physics/energy_term.hpp"
#include "fling/physics/strain_rate_damping.hpp"
#include "fling/physics/viscous_damping.hpp"

namespace fling {

struct MechanicalSystem {
  VecX node_mass;  ///< #nodes, kg (> 0)
  int num_anchors = 0;
  std::vector<std::shared_ptr<const EnergyTerm>> terms;
  /// Viscous material damping D (Kelvin–Voigt); null: none. Not a potential of x: the step model folds it in
  /// with the scheme's velocity (sim/step_model.hpp).
  std::shared_ptr<const ViscousDamping> viscosity;
  /// Rotation-free damping on the Green strain rate; null: none. Not a potential of x either: the step model
  /// folds it in with the scheme's backward difference of the strain (sim/step_model.hpp).
  std::shared_ptr<const StrainRateDamping> strain_rate_damping;

  int num_nodes() const { return static_cast<int>(node_mass.size()); }
  int num_dofs() const { return 3 * num_nodes(); }
  /// The diagonal of the mass matrix M (#nodes·3), kg.
  VecX mass_diagonal() const;

  /// W(x, a), J (+inf when some term is not admissible).
  double energy(const VecX& x, const VecX& anchors) const;
  /// g = ∂W/∂x (overwrites g).
  void gradient(const VecX& x, const VecX& anchors, VecX& g) const;
  /// energy and gradient in one pass over each term, bit for bit theirs; g is unspecified when W is +inf.
  double energy_and_gradient(const VecX& x, const VecX& anchors, VecX& g) const;
  /// d2_aa = ∂²(λᵀ∇ₓW)/∂a² (#anchors·3 square) and d2_xa = ∂²(λᵀ∇ₓW)/∂x∂a (#nodes·3 × #anchors·3), summed
  /// over the terms (EnergyTerm::add_anchor_second_contractions); overwrites both, resizing only when their
  /// shapes differ. @param lambda #nodes·3
  void anchor_second_contractions(const VecX& x, const VecX& anchors, const VecX& lambda, MatX& d2_aa,
                                  MatX& d2_xa) const;
};

}  // namespace fling
