// SPDX-License-Identifier: MIT
#pragma once
/// Rotation-free material damping: the dissipation potential on the rate of the Green strain E = ½(FᵀF − I),
///   R = (η/2) Σ_t V_t ‖Ė_t‖²_F,
/// which vanishes on rigid motion (E is invariant under every rotation), unlike Kelvin–Voigt on Ḟ
/// (viscous_damping.hpp), which also drags a rigid swing. A step takes the scheme's backward difference of E
/// itself, Ė_{i+1} = Σ_j w_j E(x_{i+1−j}) with w_j = b_j/h, so the step stays the minimization of an
/// incremental potential in x = x_{i+1}:
///   Ψ(x) = Σ_t (η V_t / 2w₀) ‖w₀ E_t(x) + L_t‖²,   L_t = Σ_{j≥1} w_j E_t(x_{i+1−j}) (the lagged part),
/// whose gradient ∇Ψ = Σ_t η V_t (F_t Ė_t) G_tᵀ is the damping force, and a rigid motion of any size costs
/// nothing. The price: the force is nonlinear in the lagged states, so ∂g/∂x_{i+1−j} (`add_lag_product`)
/// depends on x_{i+1} and x_{i+1−j}. For pure stretching at F = I it equals Kelvin–Voigt with the same η.
/// Why this model: docs/identification.md, "Rotation-free damping".
#include <array>
#include <vector>

#include "fling/mesh/tet_mesh.hpp"
#include "fling/physics/energy_term.hpp"
#include "fling/physics/tet_elements.hpp"

namespace fling {

/// Per tet, a 3×3 symmetric strain (rate) field: L_t, or Ė_t.
using TetStrains = std::vector<Mat3>;

class StrainRateDamping {
 public:
  /// @param viscosity η, Pa·s (> 0); @param node_offset index of the mesh's node 0 in the system
  StrainRateDamping(const TetMesh& mesh, double viscosity, int node_offset = 0);

  double viscosity() const { return eta_; }
  int num_tets() const { return tets_.size(); }

  /// lag[t] += w · E_t(x) (the lagged part L of Ė, one state at a time); an empty `lag` starts at zero.
  void add_strain(const VecX& x, double w, TetStrains& lag) const;
  /// Ψ(x) with w₀ = b₀/h > 0 and the lagged part `lag`, J.
  double value(const VecX& x, double w0, const TetStrains& lag) const;
  /// g += ∇Ψ(x) = the damping force ∂R/∂ẋ at Ė = w₀E(x) + L.
  void add_gradient(const VecX& x, double w0, const TetStrains& lag, VecX& g) const;
  /// The entries of ∇²Ψ (per tet, the column-major 12×12 block; ViscousDamping::matrix_pattern's order).
  void hessian_pattern(std::vector<SparseEntry>& entries) const;
  /// ∇²Ψ(x) = Σ_t η V_t [(G Ė Gᵀ) ⊗ I₃ + w₀ (∂E/∂x)ᵀ(∂E/∂x)] in `hessian_pattern` order; `projected`
  /// replaces Ė by its positive part in the first (the only indefinite) term.
  void hessian_values(const VecX& x, double w0, const TetStrains& lag, HessianMode mode, double* out) const;
  /// out += scale · (∂∇Ψ/∂x_lag) · v, the block of a lagged state x_lag of weight w = b_j/h, at x (= x_{i+1}):
  /// per tet w η V F sym(F_lagᵀ dF_v) Gᵀ; `transpose`: its transpose, w η V F_lag sym(Fᵀ dF_v) Gᵀ.
  void add_lag_product(const VecX& x, const VecX& x_lag, double w, const VecX& v, double scale, VecX& out,
                       bool transpose) const;
  /// The adjoint-weighted second derivatives of λᵀ∇Ψ (the exact Hessian's tensor terms,
  /// opt/full_newton_hessian.hpp), each in `hessian_pattern` order. In x = x_{i+1}: ∂²(λᵀ∇Ψ)/∂x²
  /// = Σ_t η V w₀ [(G S Gᵀ) ⊗ I₃ + B_xᵀC + CᵀB_x], S = sym(FᵀΛ), Λ = [λ corners]·G, B_x and C the Voigt
  /// derivatives of sym(FᵀdF) and sym(ΛᵀdF). Ψ's lag part L enters only through Ė, linearly, so this does
  /// not depend on L.
  void tensor_values(const VecX& x, double w0, const VecX& lambda, double* out) const;
  /// For a lagged state x_lag of weight w: `cross` = ∂²(λᵀ∇Ψ)/∂x∂x_lag (rows x, columns x_lag) = Σ_t η V w CᵀB_lag,
  /// `own` = ∂²(λᵀ∇Ψ)/∂x_lag² = Σ_t η V w (G S Gᵀ) ⊗ I₃ (symmetric). Distinct lagged states do not mix.
  void lag_tensor_values(const VecX& x, const VecX& x_lag, double w, const VecX& lambda, double* cross,
                         double* own) const;
  /// The block ∂∇Ψ/∂x_lag of `add_lag_product` as values in `hessian_pattern` order (rows x, columns x_lag):
  /// per tet η V w B_xᵀB_lag (the Voigt derivatives of sym(FᵀdF) and sym(F_lagᵀdF)). Not symmetric.
  void lag_block_values(const VecX& x, const VecX& x_lag, double w, double* out) const;
  /// R at the strain rates `rate` (per tet Ė), W: for tests and energy balances.
  double dissipation(const TetStrains& rate) const;

 private:
  Mat3 deformation(const VecX& x, int t) const;

  TetElements tets_;
  double eta_;
};

}  // namespace fling
