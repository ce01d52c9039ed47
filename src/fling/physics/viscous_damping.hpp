// SPDX-License-Identifier: MIT
#pragma once
/// Viscous material damping (Kelvin–Voigt, linear in the rate of the deformation gradient): the dissipation
/// potential of a linear-tet mesh
///   R(ẋ) = (η/2) Σ_t V_t ‖Ḟ_t‖²_F,  Ḟ_t = F_t(ẋ) = [ẋ_0 … ẋ_3]·G_t (F is linear in the corners),
/// and its force −∂R/∂ẋ = −D ẋ with the constant, symmetric positive semi-definite
///   D = η Σ_t V_t (G_t G_tᵀ ⊗ I₃)   (#x × #x, the elastic Hessian's stencil; D·translation = 0).
/// The step (sim/step_model.hpp) uses the scheme's backward-difference velocity ẋ_{i+1} = Σ_j b_j x_{i+1−j}/h,
/// so its residual gains D Σ_j (b_j/h) x_{i+1−j}: the gradient of the convex (b₀/2h)(x − z)ᵀD(x − z) in
/// x_{i+1}, linear in every lagged state. Why this model: docs/identification.md.
#include <array>
#include <vector>

#include "fling/mesh/tet_mesh.hpp"
#include "fling/physics/energy_term.hpp"
#include "fling/physics/tet_elements.hpp"

namespace fling {

class ViscousDamping {
 public:
  /// @param viscosity η, Pa·s (≥ 0); @param node_offset index of the mesh's node 0 in the system
  ViscousDamping(const TetMesh& mesh, double viscosity, int node_offset = 0);

  double viscosity() const { return eta_; }
  /// The entries of D (rows and columns index x), in the order `matrix_values` writes them (per tet, the
  /// column-major 12×12 block, as ElasticEnergy::hessian_pattern).
  void matrix_pattern(std::vector<SparseEntry>& entries) const;
  /// D's values in `matrix_pattern` order, N·s/m.
  void matrix_values(double* out) const;
  /// R(v) = ½ vᵀ D v, W (for tests and the docs' energy balance). @param v #nodes·3, m/s
  double dissipation(const VecX& v) const;
  /// out += D v. @param v #nodes·3
  void add_product(const VecX& v, VecX& out) const;

 private:
  TetElements tets_;
  std::vector<Eigen::Matrix4d> blocks_;  ///< η V G Gᵀ per tet (the 12×12 block is this ⊗ I₃)
  double eta_;
};

}  // namespace fling
