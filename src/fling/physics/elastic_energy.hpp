// SPDX-License-Identifier: MIT
#pragma once
/// E_el(x) = Σ_t V_t Ψ(F_t(x)) over a tetrahedral mesh (Eq. 1), linear elements, rest-shape data precomputed.
#include <array>
#include <vector>

#include "fling/mesh/tet_mesh.hpp"
#include "fling/physics/energy_term.hpp"
#include "fling/physics/neo_hookean.hpp"
#include "fling/physics/tet_elements.hpp"

namespace fling {

class ElasticEnergy final : public EnergyTerm {
 public:
  /// @param node_offset index of the mesh's node 0 in the system's node numbering
  /// @param mu shear modulus, Pa; @param kappa the second parameter of Eq. 1, Pa (see neo_hookean.hpp)
  ElasticEnergy(const TetMesh& mesh, double mu, double kappa, int node_offset = 0);

  std::string_view name() const override { return "elastic"; }
  double value(const VecX& x, const VecX& anchors) const override;
  void add_gradient(const VecX& x, const VecX& anchors, VecX& g) const override;
  /// One pass: each tet's deformation gradient once, for its energy and its stress.
  double add_value_and_gradient(const VecX& x, const VecX& anchors, VecX& g) const override;
  void hessian_pattern(std::vector<SparseEntry>& entries) const override;
  void hessian_values(const VecX& x, const VecX& anchors, HessianMode mode, double* out) const override;
  /// Per tet, tet_hessian_directional with dX the corners of v (analytic third derivative of Eq. 1).
  void hessian_directional_values(const VecX& x, const VecX& anchors, const VecX& v, double* out) const override;

  /// ∂(∇ₓE_el)/∂μ and ∂(∇ₓE_el)/∂κ (Eq. 1 is linear in both): g_mu += ∇ₓE_el at (μ, κ) = (1, 0), g_kappa += at
  /// (0, 1). For material identification (ident/parameter_sensitivity.hpp). @param x admissible (no inverted tet)
  void add_parameter_gradients(const VecX& x, VecX& g_mu, VecX& g_kappa) const;

  int num_tets() const { return tets_.size(); }
  double mu() const { return mu_; }
  double kappa() const { return kappa_; }

 private:
  TetElements tets_;
  double mu_, kappa_;
};

}  // namespace fling
