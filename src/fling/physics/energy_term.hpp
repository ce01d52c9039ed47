// SPDX-License-Identifier: MIT
#pragma once
/// One potential-energy term W_k(x, a) of the mechanical system: value, gradient and sparse Hessian, and the
/// mixed block ∂(∇ₓW_k)/∂a for terms that depend on kinematic anchors (the points the robot moves), and the
/// contractions of the third derivative with a vector that the exact second-order derivatives need: along x
/// (`hessian_directional_values`, same pattern as the Hessian) and the anchor blocks
/// (`add_anchor_second_contractions`).
///
/// x is the stacked #nodes·3 vector of node positions (m); a is the stacked #anchors·3 vector of anchor
/// points (m). Sparse outputs follow a fixed-pattern protocol: a term declares its (row, col) entries once
/// (`*_pattern`), and every evaluation writes exactly that many values in the same order (`*_values`),
/// zeros included (an inactive contact or a slack cable), so the assembled matrices keep one sparsity
/// pattern and the sparse factorization's symbolic analysis runs once per model.
#include <cmath>
#include <string_view>
#include <vector>

#include "fling/core/types.hpp"

namespace fling {

/// Exact Hessian, or each element's block projected to positive semi-definite (Newton may project; the
/// implicit-function-theorem derivatives must use the exact matrix).
enum class HessianMode { exact, projected };

class EnergyTerm {
 public:
  virtual ~EnergyTerm() = default;
  virtual std::string_view name() const = 0;

  /// W_k(x, a), J. +inf where the configuration is not admissible (an inverted tetrahedron).
  virtual double value(const VecX& x, const VecX& anchors) const = 0;
  /// g += ∂W_k/∂x (#nodes·3).
  virtual void add_gradient(const VecX& x, const VecX& anchors, VecX& g) const = 0;
  /// value and add_gradient in one pass over the term (what every Newton trial point needs), the same values
  /// bit for bit; g is unspecified when the value is not finite. Default: the two calls.
  virtual double add_value_and_gradient(const VecX& x, const VecX& anchors, VecX& g) const {
    const double e = value(x, anchors);
    if (std::isfinite(e)) add_gradient(x, anchors, g);
    return e;
  }

  /// Appends the entries of ∂²W_k/∂x² this term writes (rows and columns index x).
  virtual void hessian_pattern(std::vector<SparseEntry>& entries) const = 0;
  /// Writes the values of the entries declared by `hessian_pattern`, in order, to `out`.
  virtual void hessian_values(const VecX& x, const VecX& anchors, HessianMode mode, double* out) const = 0;

  /// Writes, in the order of `hessian_pattern`, the values of d/dε ∇ₓ²W_k(x + εv, a) at ε = 0: the third
  /// derivative contracted with v on one x index, T_jk = Σ_l ∂³W_k/∂x_j∂x_k∂x_l v_l (symmetric). With v = λ
  /// this is ∂²(λᵀ∇ₓW_k)/∂x², the x–x block of the exact Newton Hessian's tensor terms (Eq. 10,
  /// opt/full_newton_hessian.hpp). Always exact, never projected. A term whose Hessian does not depend on x
  /// writes zeros (its pattern stays the pattern).
  /// @param v #nodes·3 (any unit; the values have the unit of v·N/m²)
  virtual void hessian_directional_values(const VecX& x, const VecX& anchors, const VecX& v, double* out) const = 0;

  /// Appends the entries of ∂(∂W_k/∂x)/∂a (rows index x, columns index a). Default: no anchors.
  virtual void anchor_jacobian_pattern(std::vector<SparseEntry>& /*entries*/) const {}
  /// Writes the values of the entries declared by `anchor_jacobian_pattern`, in order, to `out`.
  virtual void anchor_jacobian_values(const VecX& /*x*/, const VecX& /*anchors*/, double* /*out*/) const {}

  /// The third derivative of W_k contracted with a vector λ on its x index, in the two blocks the control
  /// derivatives need (∂²(λᵀg)/∂u² and ∂²(λᵀg)/∂x∂u, sim/control_derivatives.hpp):
  ///   d2_aa += ∂²(λᵀ∇ₓW_k)/∂a²   (#anchors·3 × #anchors·3, symmetric),
  ///   d2_xa += ∂²(λᵀ∇ₓW_k)/∂x∂a  (#nodes·3 × #anchors·3; rows index x, columns index a).
  /// Dense, because the anchors are few (tens). Both outputs must already have their sizes; the method only
  /// adds. Default: the term has no anchors, so it adds nothing; a term whose ∇ₓW_k is nonlinear in a must
  /// override it (the generic energy test checks both blocks against finite differences).
  /// @param lambda #nodes·3 (any unit; the outputs have the unit of λ·force per m²)
  virtual void add_anchor_second_contractions(const VecX& /*x*/, const VecX& /*anchors*/, const VecX& /*lambda*/,
                                              MatX& /*d2_aa*/, MatX& /*d2_xa*/) const {}
};

}  // namespace fling
